#include "run/frame_read_ahead.h"

namespace inkplay::app {

FrameReadAhead::FrameReadAhead(const FrameSource& source, int width, int height)
    : m_source(source), m_width(width), m_height(height)
{
}

void FrameReadAhead::prefetch(const std::string& path, int number)
{
    if (m_pending.valid() && m_path == path)
        return;
    m_path = path;  // (a prefetch nobody took is waited for as m_pending is replaced)
    m_pending = std::async(std::launch::async,
                           [this, path, number] { return m_source.read(path, number, m_width, m_height); });
}

sim::FramePixels FrameReadAhead::take(const std::string& path, int number)
{
    if (m_pending.valid() && m_path == path) {
        m_path.clear();
        return m_pending.get();
    }
    return m_source.read(path, number, m_width, m_height);
}

}  // namespace inkplay::app

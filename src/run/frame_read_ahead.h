#pragma once
/// \file frame_read_ahead.h
/// The next input frame read (and colour-converted) on its own thread while the
/// current one simulates (the rule: I/O never stalls the step).

#include "app/frame_source.h"

#include <future>
#include <string>

namespace inkplay::app {

class FrameReadAhead {
public:
    /// Frames of another size than width x height are an error, as FrameSource says.
    /// A read still running when it is replaced or destroyed is waited for (a future
    /// of std::async blocks there); its error, if any, is dropped: nobody asked.
    FrameReadAhead(const FrameSource& source, int width, int height);

    /// Starts reading `path`, frame `number`, in the background, unless it is already
    /// being read.
    void prefetch(const std::string& path, int number);
    /// The pixels of `path`: from the read started by prefetch(), or read now.
    /// Throws what reading it threw, at this point, as a plain read would.
    sim::FramePixels take(const std::string& path, int number);

private:
    const FrameSource& m_source;
    int m_width, m_height;
    std::string m_path;  ///< what m_pending reads
    std::future<sim::FramePixels> m_pending;
};

}  // namespace inkplay::app

#include "app/frame_writer_thread.h"

namespace inkplay::app {

FrameWriterThread::FrameWriterThread(const FrameSink& sink, std::function<void(const std::string&, int)> written,
                                     std::function<void(int, const std::string&)> failed)
    : m_sink(sink), m_written(std::move(written)), m_failed(std::move(failed)), m_thread([this] { run(); })
{
}

FrameWriterThread::~FrameWriterThread()
{
    {
        std::unique_lock lock(m_mutex);
        m_changed.wait(lock, [this] { return !m_waiting && !m_busy; });
        m_stop = true;
    }
    m_changed.notify_all();
    m_thread.join();
}

void FrameWriterThread::rethrow_failure()
{
    if (m_failure)
        std::rethrow_exception(m_failure);
}

void FrameWriterThread::push(FrameSink::Captured frame)
{
    std::unique_lock lock(m_mutex);
    m_changed.wait(lock, [this] { return !m_waiting || m_failure; });
    rethrow_failure();
    m_waiting = std::move(frame);
    m_changed.notify_all();
}

void FrameWriterThread::finish()
{
    std::unique_lock lock(m_mutex);
    m_changed.wait(lock, [this] { return (!m_waiting && !m_busy) || m_failure; });
    rethrow_failure();
}

void FrameWriterThread::run()
{
    for (;;) {
        FrameSink::Captured frame;
        {
            std::unique_lock lock(m_mutex);
            m_changed.wait(lock, [this] { return m_waiting || m_stop; });
            if (!m_waiting)
                return;
            frame = std::move(*m_waiting);
            m_waiting.reset();
            m_busy = true;
            m_changed.notify_all();
        }
        std::exception_ptr failure;
        const int number = frame.output_number;
        try {
            const std::string name = m_sink.write(std::move(frame));
            m_written(name, number);
        } catch (const std::exception& e) {
            failure = std::current_exception();
            m_failed(number, e.what());
        } catch (...) {
            failure = std::current_exception();
        }
        std::unique_lock lock(m_mutex);
        m_busy = false;
        if (failure && !m_failure)
            m_failure = failure;
        if (m_failure)
            m_waiting.reset();  // nothing after a failed frame is written
        m_changed.notify_all();
    }
}

}  // namespace inkplay::app

#include "run/frame_writer_thread.h"

#include "common/numbers.h"

#include <chrono>
#include <cstdlib>

namespace inkplay::app {

namespace {
/// A test hook (tests/e2e/test_checkpoint.py): INKPLAY_TEST_WRITE_DELAY_MS slows every
/// write by that much, so that a test can kill a run while frames are queued.
int test_write_delay_ms()
{
    const char* v = std::getenv("INKPLAY_TEST_WRITE_DELAY_MS");
    return v ? parse_integer<int>(v).value_or(0) : 0;
}
}  // namespace

FrameWriterThread::FrameWriterThread(const FrameSink& sink, std::function<void(const std::string&, int)> written,
                                     std::function<void(int, const std::string&)> failed)
    : m_sink(sink), m_written(std::move(written)), m_failed(std::move(failed)), m_delay_ms(test_write_delay_ms()),
      m_thread([this] { run(); })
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
            if (m_delay_ms > 0)
                std::this_thread::sleep_for(std::chrono::milliseconds(m_delay_ms));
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

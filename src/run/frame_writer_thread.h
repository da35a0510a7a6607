#pragma once
/// \file frame_writer_thread.h
/// Writes captured frames on a thread of its own, in order, while the simulation
/// goes on (the rule: I/O never stalls the step). At most one frame waits.

#include "app/frame_sink.h"

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace inkplay::app {

class FrameWriterThread {
public:
    /// `written(name, number)` is called on the writer thread after each frame is
    /// complete, `failed(number, reason)` when one could not be written.
    FrameWriterThread(const FrameSink& sink, std::function<void(const std::string&, int)> written,
                      std::function<void(int, const std::string&)> failed);
    /// Waits for the frames handed over, then stops; an error is not rethrown here.
    ~FrameWriterThread();
    FrameWriterThread(const FrameWriterThread&) = delete;
    FrameWriterThread& operator=(const FrameWriterThread&) = delete;

    /// Hands a frame over; waits while another is still waiting. Rethrows the
    /// error of an earlier frame, if one failed.
    void push(FrameSink::Captured frame);
    /// Waits until every frame handed over is written; rethrows a failure.
    void finish();

private:
    void run();
    void rethrow_failure();

    const FrameSink& m_sink;
    std::function<void(const std::string&, int)> m_written;
    std::function<void(int, const std::string&)> m_failed;
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::optional<FrameSink::Captured> m_waiting;
    bool m_busy = false, m_stop = false;
    std::exception_ptr m_failure;
    int m_delay_ms = 0;  ///< the test hook's delay before each write
    std::thread m_thread;
};

}  // namespace inkplay::app

#pragma once
/// \file reporter.h
/// Everything the run tells the user (thesis 4.2.3): facts at start, warnings,
/// per-step lines with -v, and progress (a bar in a terminal, plain lines in a log).
/// All of it goes to stderr, as with ffmpeg and oiiotool's messages: stdout is for
/// results (--check, -c, --version), so `inkplay ... > log` still shows the bar.
/// Safe to call from the writer thread and the main thread at once.

#include <cstdio>
#include <mutex>
#include <string>

namespace inkplay::app {

enum class Verbosity { quiet, normal, verbose };
/// automatic: a bar in a terminal, `progress:` lines in a log; farm: the lines farm
/// managers parse (`ALF_PROGRESS n%` for Tractor, `Progress: n%` for Deadline) and
/// `inkplay: frame N ok` / `inkplay: frame N FAILED: reason`.
enum class ProgressStyle { automatic, farm };

class Reporter {
public:
    explicit Reporter(Verbosity verbosity, ProgressStyle style = ProgressStyle::automatic,
                      std::FILE* stream = stderr);
    ~Reporter();

    void info(const std::string& line);     ///< normal and verbose
    void detail(const std::string& line);   ///< verbose only (`step 9: deposit ...`)
    void warning(const std::string& line);  ///< always
    /// Frame `done` of `total` (output number `frame`) finished; `what` names the file.
    void progress(int done, int total, const std::string& what, int frame = 0);
    /// Frame `frame` failed (farm style only; the error itself is printed by main).
    void frame_failed(int frame, const std::string& reason);
    /// `inkplay: frame N interrupted: <why>` in farm mode: stopped by SIGTERM or SIGINT
    /// (a pre-emption, resumable), which a farm manager must not read as a failure.
    void frame_interrupted(int frame, const std::string& reason);

    Verbosity verbosity() const { return m_verbosity; }

private:
    void end_bar();
    /// A farm's line about one frame: "inkplay: frame N <what>: <the reason's first line>".
    void farm_frame_line(int frame, const char* what, const std::string& reason);
    Verbosity m_verbosity;
    ProgressStyle m_style;
    std::FILE* m_stream;
    bool m_tty;
    bool m_bar_open = false;
    std::mutex m_mutex;
};

}  // namespace inkplay::app

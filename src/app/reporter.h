#pragma once
/// \file reporter.h
/// Everything the run tells the user (thesis 4.2.3): facts at start, warnings,
/// per-step lines with -v, and progress (a bar in a terminal, plain lines in a log).
/// Safe to call from the writer thread and the main thread at once.

#include <cstdio>
#include <mutex>
#include <string>

namespace inkplay::app {

enum class Verbosity { quiet, normal, verbose };

class Reporter {
public:
    explicit Reporter(Verbosity verbosity, std::FILE* out = stdout, std::FILE* err = stderr);
    ~Reporter();

    void info(const std::string& line);     ///< normal and verbose
    void detail(const std::string& line);   ///< verbose only (`step 9: deposit ...`)
    void warning(const std::string& line);  ///< always, on stderr
    /// Frame `done` of `total` finished; `what` names the file written.
    void progress(int done, int total, const std::string& what);

    Verbosity verbosity() const { return m_verbosity; }

private:
    void end_bar();
    Verbosity m_verbosity;
    std::FILE* m_out;
    std::FILE* m_err;
    bool m_tty;
    bool m_bar_open = false;
    std::mutex m_mutex;
};

}  // namespace inkplay::app

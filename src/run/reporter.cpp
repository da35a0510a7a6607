#include "run/reporter.h"

#include <OpenImageIO/sysutil.h>

#include <algorithm>
#include <unistd.h>

namespace inkplay::app {

Reporter::Reporter(Verbosity verbosity, ProgressStyle style, std::FILE* stream)
    : m_verbosity(verbosity), m_style(style), m_stream(stream), m_tty(::isatty(::fileno(stream)) == 1)
{
}

Reporter::~Reporter()
{
    std::lock_guard lock(m_mutex);
    end_bar();
}

void Reporter::end_bar()
{
    if (m_bar_open) {
        std::fputc('\n', m_stream);
        m_bar_open = false;
    }
}

void Reporter::info(const std::string& line)
{
    std::lock_guard lock(m_mutex);
    if (m_verbosity == Verbosity::quiet)
        return;
    end_bar();
    std::fprintf(m_stream, "%s\n", line.c_str());
}

void Reporter::detail(const std::string& line)
{
    std::lock_guard lock(m_mutex);
    if (m_verbosity != Verbosity::verbose)
        return;
    end_bar();
    std::fprintf(m_stream, "%s\n", line.c_str());
}

void Reporter::farm_frame_line(int frame, const char* what, const std::string& reason)
{
    std::lock_guard lock(m_mutex);
    if (m_style != ProgressStyle::farm)
        return;
    const std::string one_line = reason.substr(0, reason.find('\n'));
    std::fprintf(m_stream, "inkplay: frame %d %s: %s\n", frame, what, one_line.c_str());
    std::fflush(m_stream);
}

void Reporter::frame_failed(int frame, const std::string& reason) { farm_frame_line(frame, "FAILED", reason); }

void Reporter::frame_interrupted(int frame, const std::string& reason) { farm_frame_line(frame, "interrupted", reason); }

void Reporter::warning(const std::string& line)
{
    std::lock_guard lock(m_mutex);
    end_bar();
    std::fprintf(m_stream, "inkplay: warning: %s\n", line.c_str());
}

void Reporter::progress(int done, int total, const std::string& what, int frame)
{
    std::lock_guard lock(m_mutex);
    const int percent = total > 0 ? int(100.0 * done / total) : 100;
    if (m_style == ProgressStyle::farm) {  // even with -q: farm managers read these
        std::fprintf(m_stream, "inkplay: frame %d ok\nALF_PROGRESS %d%%\nProgress: %d%%\n", frame, percent, percent);
        std::fflush(m_stream);
        return;
    }
    if (m_verbosity == Verbosity::quiet)
        return;
    if (m_tty && m_verbosity == Verbosity::normal) {
        // `[####    ]  45% 12/100 name`, one line of the terminal: a wider line would
        // wrap, and each \r would then leave the bar's first half behind.
        const std::string counts = std::to_string(done) + "/" + std::to_string(total) + " ";
        const int columns = std::max(40, OIIO::Sysutil::terminal_columns());
        const int width = std::clamp(columns - 8 - int(counts.size()) - int(what.size()), 10, 50);
        const int name_room = std::max(0, columns - 8 - int(counts.size()) - width - 1);
        const int filled = total > 0 ? width * done / total : width;
        std::fprintf(m_stream, "\r[%s%*s] %3d%% %s%.*s\033[K", std::string(size_t(filled), '#').c_str(),
                     width - filled, "", percent, counts.c_str(), name_room, what.c_str());
        m_bar_open = done < total;
        if (!m_bar_open)
            std::fputc('\n', m_stream);
    } else {
        std::fprintf(m_stream, "progress: %d/%d (%d%%) %s\n", done, total, percent, what.c_str());
    }
}

}  // namespace inkplay::app

#pragma once
/// \file error.h
/// The one exception type of InkPlay. Every layer throws it; `main` catches it
/// once, prints `what()` and exits with the code of its kind.

#include <stdexcept>
#include <string>

namespace inkplay {

/// What went wrong, which decides the process exit code (sysexits-style).
enum class ErrorKind {
    usage,          ///< bad command line                        -> 64 (EX_USAGE)
    config,         ///< bad config file or --set value           -> 78 (EX_CONFIG)
    input_missing,  ///< an input file does not exist             -> 66 (EX_NOINPUT)
    input_corrupt,  ///< an input file cannot be decoded          -> 65 (EX_DATAERR)
    output,         ///< cannot write output (permissions, disk)  -> 73 (EX_CANTCREAT)
    numerical,      ///< the simulation diverged                  -> 70 (EX_SOFTWARE)
    interrupted,    ///< SIGTERM / SIGINT                         -> 128 + signal (143 / 130)
    internal,       ///< a bug                                    -> 70
};

/// Exit code for an error kind; documented in README "Exit codes".
int exit_code(ErrorKind kind);

class Error : public std::runtime_error {
public:
    Error(ErrorKind kind, const std::string& message)
        : std::runtime_error(message), m_kind(kind) {}
    ErrorKind kind() const { return m_kind; }

private:
    ErrorKind m_kind;
};

}  // namespace inkplay

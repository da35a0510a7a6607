#pragma once
/// \file options.h
/// The command line (thesis 4.2 and oiiotool habits).

#include <string>
#include <vector>

namespace inkplay::cli {

struct Options {
    std::vector<std::string> positional;  ///< a config file and/or an input
    std::string output;                   ///< -o
    std::string frames;                   ///< --frames
    std::vector<std::string> sets;        ///< --set key=value, in order
    std::string check;                    ///< --check CONFIG
    std::string aov;                      ///< --aov LIST
    std::string colorconfig;              ///< --colorconfig
    int threads = 0;                      ///< 0: all cores
    bool verbose = false, quiet = false;
    bool list_params = false;             ///< -c / --config
    bool no_output = false;               ///< --no-output: simulate only (benchmarks)
    bool skip_existing = false;           ///< --skip-existing
    bool skip_bad_frames = false;         ///< --skip-bad-frames
    int checkpoint_every = 0;             ///< --checkpoint-every N (steps)
    bool resume = false;                  ///< --resume
    std::string resume_from;              ///< --resume-from FILE
    std::string progress = "auto";        ///< --progress auto|farm
    bool help = false, version = false;
};

/// Throws Error(usage) with ArgParse's message on a bad command line.
Options parse_options(int argc, const char** argv);
void print_help();

/// A positional argument names an input image or pattern (else a config file).
bool looks_like_image(const std::string& arg);

}  // namespace inkplay::cli

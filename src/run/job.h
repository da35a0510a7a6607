#pragma once
/// \file job.h
/// One run of the tool, as the command line (or a host) describes it.

#include "config/param_set.h"

#include <string>
#include <vector>

namespace inkplay::app {

struct Job {
    config::ParamSet params;            ///< resolved: defaults, config file, --set
    std::string config_file;            ///< "" when none was read
    std::string input;                  ///< input argument; "" = the config's tiff_in
    std::string output;                 ///< -o pattern; "" = thesis mode (tiff_out)
    std::vector<int> frames;            ///< --frames
    std::vector<std::string> aovs;      ///< --aov
    std::string colorconfig;            ///< --colorconfig
    std::string shipped_colorconfig;    ///< ocio/config.ocio found beside the binary
    bool write_output = true;           ///< false: --no-output
    bool skip_existing = false;         ///< --skip-existing
    bool skip_bad_frames = false;       ///< --skip-bad-frames
    bool farm = false;                  ///< --progress farm: no silent fallbacks (a missing grain texture)
    int checkpoint_every = 0;           ///< --checkpoint-every N; 0 = no checkpoints
    bool resume = false;                ///< --resume
    std::string resume_from;            ///< --resume-from FILE
};

}  // namespace inkplay::app

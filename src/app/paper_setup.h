#pragma once
/// \file paper_setup.h
/// The three paper textures for a run (thesis 4.4.3-4.4.6).

#include "config/param_set.h"
#include "sim/plane.h"

#include <string>
#include <vector>

namespace inkplay::app {

struct Paper {
    sim::Plane grain, alum, pinning;
    std::vector<std::string> warnings, notes;
};

/// Paths set in a config file are relative to it; defaults and --set values are
/// relative to the output folder, so generated textures travel with the frames.
/// Without `save_generated` (the host plugins), alum and pinning are generated in
/// memory and no file is read or written for them; the grain is still a file.
Paper setup_paper(const config::ParamSet& params, int width, int height, const std::string& output_dir,
                  bool save_generated = true);

}  // namespace inkplay::app

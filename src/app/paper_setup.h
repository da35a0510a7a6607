#pragma once
/// \file paper_setup.h
/// The paper of a run (docs/model.md "Paper"): generated from the `paper` recipe and
/// the seed, or the thesis' way, a scanned grain with alum and pinning textures saved
/// for the next run.

#include "config/param_set.h"
#include "sim/paper/paper.h"

#include <string>
#include <vector>

namespace inkplay::app {

struct Paper {
    sim::PaperTextures textures;
    std::vector<std::string> warnings, notes;
    std::string description;  ///< for the start-up report: "generated sized-xuan (seed 1, 200 dpi)"
};

/// Paths set in a config file are relative to it; --set values are relative to the
/// output folder, so saved textures travel with the frames. Without
/// `save_generated` (the host plugins), no alum or pinning file is read or written.
/// A configured grain texture that is missing gives the thesis' blank paper and a
/// warning, or with `strict` (a farm run) an Error(input_missing).
Paper setup_paper(const config::ParamSet& params, int width, int height, const std::string& output_dir,
                  bool save_generated = true, bool strict = false);

/// A paper inside objects or mattes (docs/art-direction.md "Papers per object"): the
/// preset `paper` generated as the shot would be on it, with the shot's seed; always
/// generated (a scanned grain belongs to the shot's own paper).
sim::PaperTextures object_paper(const config::ParamSet& params, const std::string& paper, int width, int height);

}  // namespace inkplay::app

#pragma once
/// \file ink_params.h
/// The bridge from resolved config values to what sim/ takes.

#include "config/param_set.h"
#include "sim/paper/paper.h"
#include "sim/pigment/pigments.h"
#include "sim/params.h"
#include "sim/stamp.h"

namespace inkplay::app {

/// temporal: how the frames of a shot relate (the parameter decoded here only).
enum class Temporal {
    accumulate,  ///< the thesis' sheet: every frame lands on the same paper
    follow,      ///< a moving shot: the paper and its ink go where the content went
};
Temporal temporal(const config::ParamSet& params);
inline bool follows(const config::ParamSet& params) { return temporal(params) == Temporal::follow; }

sim::InkParams ink_params(const config::ParamSet& params);
/// The palette `pigments` names (docs/pigments.md); null when it
/// names none. Throws Error(config) naming the parameter's origin for an unknown name.
std::shared_ptr<const sim::Palette> palette(const config::ParamSet& params);
/// The pigments a config defines (`pigment` lines), checked (sim::pigment_problem).
std::vector<sim::Pigment> own_pigments(const config::ParamSet& params);
/// The constituents the model carries: a palette's pigments, else C, M, Y.
sim::Channels channels(const config::ParamSet& params);
sim::StampRules stamp_rules(const config::ParamSet& params);
/// The generated paper's recipe (paper.h) from the Paper parameters.
sim::PaperRecipe paper_recipe(const config::ParamSet& params);

}  // namespace inkplay::app

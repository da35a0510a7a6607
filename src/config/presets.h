#pragma once
/// \file presets.h
/// Parameters that come in bundles, picked by one parameter's value: the papers of
/// `paper` (the recipe of the generated textures and the model parameters that belong
/// to the paper) and the motion-vector conventions of `motionVectors` and
/// `velocityVectors` (which layer and channels, which direction, which way y points:
/// docs/motion.md). A preset only fills in what nobody set: the table's defaults give
/// way to it, a config file or --set wins.

#include "config/param_set.h"

#include <string>
#include <utility>
#include <vector>

namespace inkplay::config {

struct Preset {
    std::string name;
    std::string description;
    std::vector<std::pair<std::string, std::string>> values;  ///< parameter, value as written
};

/// The presets one parameter picks from.
struct PresetFamily {
    std::string selector;  ///< the parameter whose value names the preset: "paper"
    std::string title;     ///< for `inkplay -c`
    std::vector<Preset> presets;
};

/// Every family, in the order `inkplay -c` lists them.
const std::vector<PresetFamily>& preset_families();

/// Sets the values of each family's chosen preset on every parameter still at its
/// default, with the origin "<selector> <name>" ("paper xuan", "motionVectors blender").
void apply_presets(ParamSet& params);

/// `params` as a shot on the paper preset `paper` would have them (a paper per object,
/// docs/art-direction.md): what any paper preset sets takes that paper's value, or the
/// table's default where it sets nothing, unless the user set it.
ParamSet with_paper(const ParamSet& params, const std::string& paper);

}  // namespace inkplay::config

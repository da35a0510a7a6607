#pragma once
/// \file render.h
/// Phase 9 (docs/model.md "Render"): what the paper looks like, and the inspection maps (AOVs).

#include "sim/params.h"
#include "sim/planes.h"
#include "sim/state.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace inkplay::sim {

/// RGB in the display-referred working space, and alpha.
struct Rendered {
    std::array<Plane, 4> rgba;
};

/// Phase 9: the colour of the paper with its ink, over white, in the working space
/// (alpha 1). The ink at a site is its fixture plus the pigment its water carries
/// and the pigment in the surface water on it (concentration x water); its mean
/// concentration C and its amount (the alpha
/// pigment's) give, by Beer-Lambert, a transmittance (1 - C)^amount: a unit amount of
/// ink shows thesis eq. 6's 1 - C, more is darker without clipping, less is paler.
/// With boundary trimming (MoXi), a site is bare paper where
/// rho_trim + trim_scale * (G + trim_bias) < 0: the faint outermost water leaves no
/// mark, and the edge it leaves follows the grain.
Rendered render(const State& st, const InkParams& params);

/// One named map of the state, as EXR channels (`water.Y`, `velocity.x` ...).
struct Aov {
    std::string name;                  ///< layer name, e.g. "velocity"
    std::vector<std::string> channels; ///< channel suffixes, e.g. {"x", "y"}
    std::vector<const Plane*> planes;  ///< one per channel
    std::vector<std::shared_ptr<const Plane>> owned = {};  ///< planes made for the map (a constant's)
};

/// The maps, in the order of thesis 4.2.3's number keys 0-9.
const std::vector<std::string>& aov_names();
/// The map called `name`, or throws Error(usage) listing the names. "direction" (the
/// per-site parameters, art direction) shows `params`' values: directed or constant.
Aov aov(const State& st, const std::string& name, const InkParams* params = nullptr);

}  // namespace inkplay::sim

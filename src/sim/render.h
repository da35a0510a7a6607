#pragma once
/// \file render.h
/// Phase 9 (model.md): what the paper looks like, and the inspection maps (AOVs).

#include "sim/params.h"
#include "sim/plane.h"
#include "sim/state.h"

#include <array>
#include <string>
#include <vector>

namespace inkplay::sim {

/// Unpremultiplied RGB in the display-referred working space, and alpha.
struct Rendered {
    std::array<Plane, 4> rgba;
};

/// Fixture plus still-wet flow pigment, CMY back to RGB (R = 1 - C ...). The colour
/// is chosen so that the premultiplied pixel, over white paper, is exactly 1 - C:
/// unpremultiplied RGB = 1 - C/A, with A the advected alpha pigment. With
/// boundary trimming (MoXi), a site is bare paper where
/// rho_trim + trim_scale * (G + trim_bias) < 0: the faint outermost water leaves no
/// mark, and the edge it leaves follows the grain.
Rendered render(const State& st, const InkParams& params);

/// One named map of the state, as EXR channels (`water.Y`, `velocity.x` ...).
struct Aov {
    std::string name;                  ///< layer name, e.g. "velocity"
    std::vector<std::string> channels; ///< channel suffixes, e.g. {"x", "y"}
    std::vector<const Plane*> planes;  ///< one per channel
};

/// The maps, in the order of thesis 4.2.3's number keys 0-9.
const std::vector<std::string>& aov_names();
/// The map called `name`, or throws Error(usage) listing the names.
Aov aov(const State& st, const std::string& name);

}  // namespace inkplay::sim

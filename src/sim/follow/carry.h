#pragma once
/// \file carry.h
/// Moving shots (temporal follow, docs/model.md "Moving shots"): between two frames,
/// the paper and everything on it go where the picture's content went. Each site takes
/// what the motion vectors say was under it a frame ago (a backward warp, bilinear,
/// of amounts, so pigment and water are conserved where nothing comes into view);
/// content that was hidden, or outside the frame, comes in on fresh, dry paper. The
/// paper itself is carried as coordinates into its generated textures and sampled
/// afresh every frame, so it never blurs however far it travels, and paper stretched
/// too far fades into fresh paper over a few frames instead of popping.

#include "sim/follow/carry_rules.h"
#include "sim/planes.h"
#include "sim/stamp.h"
#include "sim/state.h"

#include <cstddef>
#include <memory>

namespace inkplay::sim {

/// Carries `st` (which must carry_along()) from frame n-1 to frame n. A zero motion
/// changes no bit.
void carry_state(State& st, const Carry& carry, const CarryRules& rules);
/// The same, taking the carry's vectors for the state's record of the motion instead
/// of copying them.
void carry_state(State& st, Carry&& carry, const CarryRules& rules);

/// Temporal follow's deposit (docs/model.md "Moving shots"): the frame's ink goes where
/// the carried paper lacks it, the part of the frame's alpha above the coverage
/// carried; where both cover, the simulated ink stays and its colour is relaxed toward
/// the frame's by `refresh_rate` a frame (each pigment's amount toward the frame's
/// colour times the ink's alpha pigment: the density the simulation made is kept). The
/// coverage becomes the frame's alpha.
void follow_deposit(State& st, Stamp& stamp, const Plane& alpha, float refresh_rate);

/// Bytes per site a moving shot adds: the carried planes and the carry's scratch.
size_t carry_bytes_per_site();

} // namespace inkplay::sim

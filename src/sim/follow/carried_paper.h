#pragma once
/// \file carried_paper.h
/// A moving shot's paper (carry.h): where in its generated textures each site's paper
/// lies, carried with the content, the camera or not at all; regenerated where it has
/// been stretched too far; and sampled into the state's grain, alum, pinning and
/// relief.

#include "sim/follow/carry_rules.h"
#include "sim/state.h"

namespace inkplay::sim {

/// Moves the paper's coordinates from frame n-1 to frame n (`s` samples the content's
/// motion) and samples the textures at them. `scratch`: at least five planes of the
/// canvas size.
void carry_paper(State& st, const Carry& carry, const CarryRules& rules, const Sampler& s, std::vector<Plane>& scratch);

/// The grain, alum, pinning and relief of `paper` at each site's coordinates in `c`
/// into `target`; where fresh paper is fading in (a few sites), the two mixed with
/// weights whose squares sum to one, which keeps the texture's contrast through the
/// fade (Bousseau et al. 2007).
void sample_paper(const Carried& c, const PaperTextures& paper, const std::array<Plane*, 4>& target);

/// How far the paper at each site is stretched or squeezed, from its coordinates'
/// derivatives against the world map's scale: max(s1 / k, k / s2) - 1 for singular
/// values s1 >= s2 and scale k; 0 across a seam (s1 > 4k: paper from two places meets,
/// which no regeneration mends).
float paper_stretch(float dxdx, float dxdy, float dydx, float dydy, float scale);

} // namespace inkplay::sim

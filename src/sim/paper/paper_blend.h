#pragma once
/// \file paper_blend.h
/// Papers per object (docs/art-direction.md "Papers per object"): a shot's paper with
/// other papers blended in by the coverage of objects or mattes, a frame at a time, so
/// that a character can stand on rice paper in a watercolour background and the edge
/// between the two stays soft.

#include "sim/paper/paper.h"
#include "sim/planes.h"

#include <vector>

namespace inkplay::sim {

struct State;

/// One paper inside one object or matte: which of the shot's object papers, and the
/// coverage (0 .. 1) of the object per site.
struct PaperLayer {
    int paper = 0;
    Plane coverage;
};

/// Sets the state's grain, alum, pinning and relief to the shot's own paper (its
/// `own_paper`, or in temporal follow its carried paper sampled where it lies now),
/// then for each layer in order, texture = lerp(texture, the layer's paper, coverage)
/// (exact at 0 and 1). In follow the object papers are sampled at the carried paper's
/// coordinates too, so that they move with the content as the shot's paper does.
void blend_papers(State& st, const std::vector<PaperTextures>& papers, const std::vector<PaperLayer>& layers);

}  // namespace inkplay::sim

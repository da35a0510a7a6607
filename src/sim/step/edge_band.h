#pragma once
/// \file edge_band.h
/// Where a wet site's sides face dry paper, spread over a band (docs/model.md,
/// "Evaporation"): the boundary evaporation epsilon_b acts on this share, the dry
/// paper around the site weighed by a Gaussian of width `edgeBand` sites, instead of
/// on the outermost site alone. A drop evaporates fastest near its contact line and
/// less further in (Deegan et al. 1997: the flux rises towards the pinned edge), so
/// the water that flows out to replace it carries pigment over a band, not to one
/// site: the darkened rim as a band (Curtis et al. 1997, 4.3.3, blur the wet area's
/// mask for the same reason).
///
/// Normalised so that along a straight edge the band's shares sum to what the
/// outermost site's own exposure is (0.3: one axial and two diagonal sides dry,
/// phases.h exposure()): epsilon_b is the same water per step and length of edge.
/// Both the plain and the fast step run this pass: the same bits.

#include "sim/params.h"
#include "sim/step/phases.h"
#include "sim/state.h"

namespace inkplay::sim {

/// The widest band, in sites either side (the Gaussian cut at 2.5 sigma).
inline constexpr int kEdgeBandMaxRadius = 10;

/// The band's separable weights: share = scale x sum g(dy) g(dx) dry(x + dx, y + dy),
/// the site itself left out.
struct EdgeBandKernel {
    int radius = 0;
    float g[2 * kEdgeBandMaxRadius + 1] = {};  ///< g[radius + n], summing to 1
    float scale = 0;
};
EdgeBandKernel edge_band_kernel(float sigma);

/// The band's share at every site of the tile, from `rho_start` (the rho the flow
/// phases start from: dry where it is not above 0; outside a closed canvas is a wall,
/// not dry paper), into `band`.
void edge_band(const State& st, const Plane& rho_start, const EdgeBandKernel& kernel, Plane& band, Tile tile);

}  // namespace inkplay::sim

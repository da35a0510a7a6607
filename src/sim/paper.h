#pragma once
/// \file paper.h
/// The three paper textures of MoXi (thesis 4.4.3-4.4.6). The grain is scanned and
/// loaded by io/; alum and pinning are generated here from a seed.

#include "sim/plane.h"

#include <cstdint>

namespace inkplay::sim {

/// Alum: random white dots on black. `density` is the fraction of sites that
/// centre a dot; each dot is a soft disc of radius about one site.
Plane generate_alum(int width, int height, std::uint64_t seed, float density);

/// Pinning: short light line segments on black. `density` is the chance that a
/// cell of `length` x `length` sites holds a segment of up to `length` sites.
Plane generate_pinning(int width, int height, std::uint64_t seed, float density, float length);

/// Repeats `tile` over width x height (seamless when the tile is tileable).
Plane tile_texture(const Plane& tile, int width, int height);

}  // namespace inkplay::sim

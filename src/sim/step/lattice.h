#pragma once
/// \file lattice.h
/// The D2Q9 lattice of the thesis (section 4.1): e0 rest, e1..e4 = N, E, S, W,
/// e5..e8 = NE, SE, SW, NW. Image rows grow downwards, so "north" is y - 1.

namespace inkplay::sim::d2q9 {

constexpr int q = 9;
constexpr int ex[q] = {0, 0, 1, 0, -1, 1, 1, -1, -1};
constexpr int ey[q] = {0, -1, 0, 1, 0, -1, 1, 1, -1};
/// Lattice weights w_i: 4/9 rest, 1/9 axial, 1/36 diagonal (thesis eq. 2).
constexpr float w[q] = {4.f / 9, 1.f / 9, 1.f / 9, 1.f / 9, 1.f / 9,
                        1.f / 36, 1.f / 36, 1.f / 36, 1.f / 36};
/// opposite[i] is the direction k with e_k = -e_i (the bounce-back partner).
constexpr int opposite[q] = {0, 3, 4, 1, 2, 7, 8, 5, 6};

}  // namespace inkplay::sim::d2q9

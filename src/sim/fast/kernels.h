#pragma once
/// \file fast/kernels.h
/// The fast path of the hottest phases: the same arithmetic as the plain phases of
/// phases.h, operation for operation, written branch-free over a row so that the
/// compiler vectorises it (selects instead of `continue`, no aliasing it must fear).
/// Same bits as the plain path, which stays as the reference: Simulation runs either
/// (set_reference_path), and tests/unit/sim_fast_path_test.cpp compares every plane.

#include "sim/phases.h"
#include "sim/vector_clones.h"

#include <bit>
#include <cstdint>

namespace inkplay::sim::fast {

/// `c ? a : b` as bit operations: always both computed, no branch the vectoriser
/// would have to if-convert (it will not turn a store it thinks conditional into an
/// unconditional one). Exactly the bits of a or of b.
[[gnu::always_inline]] inline float select(bool c, float a, float b)
{
    const std::uint32_t m = 0u - std::uint32_t(c);
    return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & m) | (std::bit_cast<std::uint32_t>(b) & ~m));
}

/// = sim::blocking.
void blocking(State& st, const InkParams& p, Tile tile);
/// = sim::collide.
void collide(State& st, const InkParams& p, Tile tile);
/// = sim::seep when no velocity is imposed this step (else the plain seep runs).
void seep(State& st, const InkParams& p, Tile tile, TileBooks& books);
/// = sim::macroscopic (the books too: sums in site order), on the distributions `f`
/// (the streamed lattice, before it is swapped into the state).
void macroscopic(State& st, std::array<Plane, d2q9::q>& f, const InkParams& p, Tile tile, TileBooks& books);
/// = sim::advect (the plain phase on a periodic canvas).
void advect(const State& st, const InkParams& p, Scratch& scratch, Tile tile);
/// = sim::fixture, on the flow pigment `pf` (the advected one, before it is swapped
/// into the state).
void fixture(State& st, std::vector<Plane>& pf, const InkParams& p, Tile tile);

}  // namespace inkplay::sim::fast

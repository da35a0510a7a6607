#pragma once
/// \file fast/kernels.h
/// The fast path of the hottest phases: the same arithmetic as the plain phases of
/// phases.h, operation for operation, written branch-free over a row so that the
/// compiler vectorises it (selects instead of `continue`, no aliasing it must fear).
/// Same bits as the plain path, which stays as the reference: Simulation runs either
/// (set_reference_path), and tests/unit/sim_fast_path_test.cpp compares every plane.

#include "sim/math.h"
#include "sim/step/phases.h"
#include "image/vector_clones.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace inkplay::sim::fast {

/// smoothstep(0, edge, x) (sim/math.h) branch-free: both sides computed, an empty
/// range (edge <= 0) a step at 0. The same bits.
[[gnu::always_inline]] inline float smoothstep_from_zero(float edge, float x)
{
    const float t = clampf((x - 0.f) / (edge - 0.f), 0.f, 1.f);
    return select(edge <= 0.f, select(x < 0.f, 0.f, 1.f), t * t * (3.f - 2.f * t));
}

/// clamp_speed (phases.h) branch-free: the scale is computed everywhere and is
/// exactly 1 where the speed is within the limit, which changes no bit.
[[gnu::always_inline]] inline void clamp_speed_branch_free(float& ux, float& uy, float limit)
{
    const float speed2 = ux * ux + uy * uy;
    const float k = speed2 > limit * limit ? limit / std::sqrt(speed2) : 1.f;
    ux *= k;
    uy *= k;
}

/// The active tiles of one tile row, left to right.
struct TileRow {
    int ty = 0;
    std::vector<Tile> tiles;
    std::vector<int> index;  ///< the tiles' indices (for their books)
};

/// = sim::blocking.
void blocking(State& st, const InkParams& p, Tile tile);
/// = sim::collide.
void collide(State& st, const InkParams& p, Tile tile);
/// = sim::deposit, branch-free; the blocks of a row that the stamp leaves dry cost a
/// scan of its water.
void deposit(State& st, const InkParams& p, const Stamp& stamp, Tile tile, TileBooks& books);
/// = sim::seep, the imposed velocity too (`impose`: the frame's `velocity` field, or
/// InkParams::initial_velocity without one, on the sites the deposit wetted),
/// except that rho_prev is left alone: the fast path's macroscopic update writes the
/// new rho into rho_prev's plane and then swaps the two (Simulation::stream_in_place),
/// so that rho_prev holds the rho the flow phases started from without a copy.
void seep(State& st, const InkParams& p, const std::array<Plane, 2>* velocity, bool impose, Tile tile,
          TileBooks& books);
/// = sim::macroscopic on the distributions f[i] (the streamed lattice wherever it is:
/// streamed_lattice()), the new rho written to `rho_new`, not to st.rho, which
/// blocking and collision still read on rows not yet updated; epsilon_b acts on
/// `dry_share` (edge_band.h). The books: the tile's
/// first bad site in row-major order whatever order its parts come in, the
/// evaporation summed per row in ordered_sum's order (stream_link.h; the plain phase
/// adds site by site: the books may differ in the last bits, the state does not).
void macroscopic(State& st, const std::array<Plane*, d2q9::q>& f, Plane& rho_new, const InkParams& p,
                 const Plane& dry_share, Tile tile, TileBooks& books);

/// Streaming in place (the values of sim::stream, without its second lattice).
/// Streaming mixes the two values of each link, f_i(x - e_i) and f_opp(x) (eq. 9),
/// into the two values leaving it; stream_links() does that for the links a tile
/// owns, those from each of its sites x to x - e_i for i in kOwnedDirections, and
/// stores each result in the slot its partner came from. Every slot belongs to one
/// link, so tiles run in parallel touching disjoint values. Until
/// rename_streamed_planes() swaps the planes of the owned directions with their
/// opposites, the streamed direction i is in the plane streamed_lattice()[i].
/// The water each link carried goes to `flux` (link_flux.h: the same owned links).
inline constexpr const int (&kOwnedDirections)[4] = kLinkDirections;
void stream_links(State& st, LinkFlux& flux, Tile tile);
std::array<Plane*, d2q9::q> streamed_lattice(State& st);
void rename_streamed_planes(State& st);
/// Blocking, collision, streaming and the macroscopic update of one tile row
/// (= sim::blocking, sim::collide, sim::stream, sim::macroscopic) row by row in one
/// sweep, while the rows are in cache: block and collide row y, stream its links
/// (which reach row y-1), then update row y-1, whose links are all done. Blocking
/// reads rho of rows y-1 .. y+1 as the step found it: macroscopic writes to
/// `rho_new`. Two rows of each tile are left to other passes: its last row must be
/// blocked and collided before the tile row below streams into it (the caller does
/// that first) and gets its macroscopic update once the tile row below has streamed
/// (last_row()). `books` is indexed by tile index. With `block` false, kappa and the
/// pinning mask are left as they are (the benchmark's plain-LBM case).
void stream_band(State& st, LinkFlux& flux, const InkParams& p, const std::array<Plane*, d2q9::q>& lattice,
                 Plane& rho_new, const Plane& dry_share, const TileRow& row, TileBooks* books, bool block = true);
/// The last row of a tile.
inline Tile last_row(Tile tile) { return {tile.x0, tile.x1, tile.y1 - 1, tile.y1}; }
}  // namespace inkplay::sim::fast

#pragma once
/// \file phases.h
/// The phases of one step (docs/model.md "One step, in order"). Each is a
/// function over one tile that reads planes of the phase before and writes its own
/// tile's sites only, so any tiling and any order of tiles over threads gives the
/// same bits. Simulation::step() runs them in order over the tiles that have water
/// near them (see simulation.h).

#include "sim/step/link_flux.h"
#include "sim/math.h"
#include "sim/params.h"
#include "sim/stamp.h"
#include "sim/state.h"

#include <array>
#include <algorithm>
#include <cmath>
#include <vector>

namespace inkplay::sim {

/// A rectangle of sites [x0, x1) x [y0, y1): the unit of work.
struct Tile {
    int x0, x1, y0, y1;
};

/// Double buffers the pull phases write into before they are swapped in.
/// (The fast path streams in place and mostly advects in place: `f` stays empty
/// unless the plain path runs, `pf` unless advection cannot run in place.)
struct Scratch {
    std::array<Plane, d2q9::q> f;
    std::vector<Plane> pf;
    TransportScratch transport;  ///< the links' water (streaming writes it) and the pigment shares
    Plane dry_share;             ///< the dry paper around each site, for epsilon_b (edge_band.h)
    void need_lattice(int width, int height);                    ///< allocates f, once
    void need_dry_share(int width, int height);                  ///< allocates dry_share, once
    void need_pigment(int width, int height, Channels channels);  ///< allocates pf, once
};

/// A site where the numbers left the model's domain (the guard of macroscopic()).
struct Divergence {
    bool found = false;
    int x = 0, y = 0;
    float rho = 0, speed = 0;
};

/// What the phases report about one tile in one step; Simulation adds the tiles up
/// in tile order, so the sums do not depend on the threads.
struct TileBooks {
    /// Count the water evaporation removes (surface, boundary): for the tests' books
    /// only (Simulation::count_evaporation), and two sums in double a site otherwise.
    bool count_evaporation = false;
    double surface = 0;     ///< water removed by epsilon_s (when counted)
    double boundary = 0;    ///< water removed by epsilon_b (when counted)
    Divergence divergence;  ///< the tile's first bad site, row by row
    bool water = false;     ///< any water left in the tile (s, rho or a distribution)
};

/// 1. Deposit: the stamp's water and pigment onto the surface.
void deposit(State& st, const InkParams& p, const Stamp& stamp, Tile tile, TileBooks& books);
/// 2. Seep (eq. 7-8, at the receptivity) and the deposited sites' imposed velocity;
/// saves rho_prev.
void seep(State& st, const InkParams& p, const std::array<Plane, 2>* velocity_field, Tile tile, TileBooks& books);
/// 3. Blocking (eq. 10) and pinning sites (eq. 13).
void blocking(State& st, const InkParams& p, Tile tile);
/// 4. BGK collision in place with psi (eq. 1, 11, 12).
void collide(State& st, const InkParams& p, Tile tile);
/// 5. Streaming with partial bounce-back (eq. 9) into scratch.f; the water each owned
/// link carried into scratch.transport.flux (link_flux.h).
void stream(const State& st, const InkParams& p, Scratch& scratch, Tile tile);
/// 6. Macroscopic update from st.f: rho, u, evaporation (surface and boundary, into
/// st.evaporated), speed clamp; epsilon_b acts on `dry_share`, the share of the dry
/// paper around each site (edge_band.h).
void macroscopic(State& st, const InkParams& p, const Plane& dry_share, Tile tile, TileBooks& books);
/// 7-8. Pigment transport and the fixture: transport.h.
/// The fraction of the pigment in play at a site that settles this step (MoXi's
/// procedure, and the pigment of a drying film).
float fixture_rate(float rho_prev, float rho, float glue, float evaporated, const InkParams& p);
/// The same with the rates given (a site's, where art direction gives them per site),
/// and `on_fibres`, the share of MoXi's rate that holds at the site (pigment adsorbs on
/// fibres: 1 on them, less between them; fibre_settling()).
inline float fixture_rate(float rho_prev, float rho, float glue, float evaporated, float mu, float xi, float eta,
                          float on_fibres = 1.f)
{
    // MoXi's fixture procedure: the fraction of water that left this step...
    const float loss = std::max(rho_prev - rho, 0.f);
    float F = rho_prev > 0.f ? loss / rho_prev : 0.f;
    // ...settles its pigment, faster in shallow water and with more glue, at least
    // eta of it, all of it faster on fibres than between them...
    const float mu_star = clampf(mu + xi * glue, 0.f, 1.f);
    F = std::max(F * (1.f - smoothstep(0.f, mu_star, rho)), eta) * on_fibres;
    // ...and a film that lost more water to the air this step than it kept is drying
    // out: the pigment of the excess settles (the suspended concentration, which
    // rises as water evaporates and leaves its pigment, at most doubles in a step).
    F = std::max(F, (evaporated - rho) / (rho + evaporated));
    // ...and everything once the site is dry.
    if (!(rho > 0.f))
        F = 1.f;
    return std::min(F, 1.f);
}

/// The share of MoXi's fixture rate at a site of grain G (the share of it fibres
/// cover), on a paper of mean grain `grain_mean`: pigment adsorbs on fibres, so it
/// settles faster on them than in the voids between them, 1 - fibre_fixture (1 - G),
/// over that share's mean on the paper, so that the paper's mean rate stays MoXi's
/// (less of it would carry more pigment to the rims). Blank paper (G = 1) settles as
/// MoXi has it.
inline float fibre_settling(float fibre_fixture, float grain, float grain_mean)
{
    return (1.f - fibre_fixture * (1.f - grain)) / (1.f - fibre_fixture * (1.f - grain_mean));
}

/// The site x + dx, y + dy: false when it is outside a closed canvas; on a periodic
/// one (tests, tileable paper) the coordinates wrap.
inline bool neighbour(const State& st, int x, int y, int dx, int dy, int& nx, int& ny)
{
    nx = x + dx;
    ny = y + dy;
    const int w = st.width(), h = st.height();
    if (st.periodic) {
        nx = (nx + w) % w;
        ny = (ny + h) % h;
        return true;
    }
    return nx >= 0 && ny >= 0 && nx < w && ny < h;
}

/// The share of a site's sides that face dry paper: (4 x dry axial + dry diagonal
/// neighbours) / 20, the D2Q9 weights of the links to them (1/9, 1/36) normalised to
/// sum to 1. `dry_axial`, `dry_diagonal`: counts (0 .. 4).
inline float exposure(int dry_axial, int dry_diagonal) { return float(4 * dry_axial + dry_diagonal) * 0.05f; }

/// Water a wet site loses to the air in one step, before the "never below zero"
/// (docs/model.md, "Evaporation"): epsilon_s from its top, more on the paper's
/// peaks (its relief), less in its valleys, and epsilon_b more where its sides
/// face dry paper.
inline float evaporation_rate(float epsilon_s, float epsilon_b, float epsilon_relief, float exposed, float relief)
{
    return epsilon_s * (1.f + epsilon_relief * (2.f * relief - 1.f)) + epsilon_b * exposed;
}
inline float evaporation_rate(const InkParams& p, float exposed, float relief)
{
    return evaporation_rate(p.epsilon_s, p.epsilon_b, p.epsilon_relief, exposed, relief);
}

/// Thesis 4.3.1's receptivity max(1 - rho/lambda, m): the share of the standing water
/// that paper holding rho takes up in a step (dry paper all of it).
inline float receptivity(float lambda, float base_mask, float rho) { return std::max(1.f - rho / lambda, base_mask); }
inline float receptivity(const InkParams& p, float rho) { return receptivity(p.lambda, p.base_mask, rho); }

/// A directed parameter at site x of row `row` (site_row), or the shot's value.
inline float at_site(const float* row, float value, int x) { return row ? row[x] : value; }

/// Lattice velocity bound applied by the clamp of phase 6 and by collision: low Mach
/// (|u| / c_s ~ 0.26), the stable range measured in docs/platform.md.
constexpr float kMaxLatticeSpeed = 0.15f;
/// A raw lattice speed above the lattice sound speed 1/sqrt(3) means the run diverged.
constexpr float kDivergedLatticeSpeed = 0.57735f;
/// A density below this is more than the undershoot of a sharp front: the run diverged.
constexpr float kNegativeDensityTolerance = -0.05f;

/// Equilibrium distribution of He-Luo's incompressible LBE with MoXi's psi (eq. 11).
inline float equilibrium(int i, float rho, float rho0_psi, float ux, float uy)
{
    const float eu = float(d2q9::ex[i]) * ux + float(d2q9::ey[i]) * uy;
    const float uu = ux * ux + uy * uy;
    return d2q9::w[i] * (rho + rho0_psi * (3.f * eu + 4.5f * eu * eu - 1.5f * uu));
}

/// Scales (ux, uy) so that its length is at most `limit`.
inline void clamp_speed(float& ux, float& uy, float limit)
{
    const float speed2 = ux * ux + uy * uy;
    if (speed2 > limit * limit) {
        const float k = limit / std::sqrt(speed2);
        ux *= k;
        uy *= k;
    }
}

}  // namespace inkplay::sim

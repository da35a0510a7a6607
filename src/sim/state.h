#pragma once
/// \file state.h
/// Everything the model knows about the paper at one instant, as SoA planes
/// (model.md "State per lattice site"). One site is one output pixel.

#include "sim/channels.h"
#include "sim/lattice.h"
#include "sim/plane.h"

#include <array>
#include <cstddef>
#include <vector>

namespace inkplay::sim {

/// rho_trim of a site that was never wet: MoXi's "small negative value on dry sites".
constexpr float kNeverWet = -1e-4f;

struct State {
    State() = default;
    State(int width, int height, Channels channels = {});

    int width() const { return rho.width(); }
    int height() const { return rho.height(); }
    long long sites() const { return (long long)width() * height(); }

    Channels channels;
    long long step = 0;  ///< steps completed
    /// The canvas edge is a closed wall (full bounce-back) unless periodic, where
    /// the lattice wraps around (the shear-wave test uses it).
    bool periodic = false;

    // Surface layer: water s, constituent concentrations ps.
    Plane s;
    std::vector<Plane> ps;
    // Flow layer: distributions, density, stored (speed-scaled) velocity, concentrations.
    std::array<Plane, d2q9::q> f;
    Plane rho, ux, uy;
    std::vector<Plane> pf;
    Plane rho_prev;  ///< rho at the start of the flow phases of the last step
    Plane rho_trim;  ///< most water the site ever held; kNeverWet where it never was
    // Fixture layer: settled concentrations px, accumulated fixed constituents h.
    std::vector<Plane> px;
    Plane h;
    // Paper: grain G, alum A, pinning P, all in [0, 1].
    Plane grain, alum, pinning;
    // Per-step derived fields (kept for inspection: --aov kappa).
    Plane kappa;
    MaskPlane pinned;     ///< 1 where the site is a pinning site this step
    MaskPlane deposited;  ///< 1 where the pending deposit added water

    /// Bytes per site of everything State allocates (the same layout the scratch
    /// buffers of Simulation add to; see Simulation::bytes_per_site()).
    static size_t bytes_per_site(Channels channels);
};

}  // namespace inkplay::sim

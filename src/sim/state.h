#pragma once
/// \file state.h
/// Everything the model knows about the paper at one instant, as SoA planes
/// (docs/model.md "State per lattice site"). One site is one output pixel.

#include "sim/channels.h"
#include "sim/step/lattice.h"
#include "sim/paper/paper.h"
#include "sim/planes.h"

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace inkplay::sim {

/// rho_trim of a site that was never wet: MoXi's "small negative value on dry sites".
constexpr float kNeverWet = -1e-4f;

/// A 2D affine map, (x, y) -> (m[0] + m[1] x + m[2] y, m[3] + m[4] x + m[5] y).
struct Affine {
    double m[6] = {0, 1, 0, 0, 0, 1};  ///< the identity
    double x(double px, double py) const { return m[0] + m[1] * px + m[2] * py; }
    double y(double px, double py) const { return m[3] + m[4] * px + m[5] * py; }
    /// This map after `first`: (this o first)(p) = this(first(p)).
    Affine after(const Affine& first) const;
};

/// What a moving shot (temporal follow, carry.h) keeps beside the ink: the coverage the
/// last frame deposited, and the paper as coordinates into its generated textures
/// (sampled afresh each frame, so carrying the paper never blurs it), with a second
/// set fading in where the paper was stretched too far.
struct Carried {
    Plane coverage;            ///< the alpha the last frame deposited, carried along
    Plane paper_x, paper_y;    ///< where in the source textures each site's paper is
    Plane next_x, next_y;      ///< the fresh paper fading in, where `fade` > 0
    Plane fade;                ///< 0 .. 1: how far the fresh paper has faded in
    Plane moved_x, moved_y;    ///< the last carry's backward vectors, in sites (--aov motion)
    /// The carry's working planes, kept from frame to frame so that no frame asks the
    /// system for fresh pages (not part of the state: never checkpointed).
    std::vector<Plane> scratch;
    PaperTextures source;      ///< the paper as generated (periodic): grain, alum, pinning, relief
    /// Site -> paper coordinates of the world that stands still (the camera's motion
    /// accumulated): fresh paper continues the background's.
    Affine world;
    /// What the state lags the screen by, where carries by a translation moved it by
    /// whole sites (follow/lag.h): site (x, y) holds the screen's (x, y) + lag, each at
    /// most half a site. 0 on a still shot and after any carry that is no translation.
    double lag[2] = {0, 0};
};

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
    /// Water the site lost to the air in the last step (epsilon_s and epsilon_b): its
    /// pigment stays behind (fixture.cpp), which is what darkens a drying stain's rim.
    Plane evaporated;
    // Fixture layer: settled concentrations px, accumulated fixed constituents h.
    std::vector<Plane> px;
    Plane h;
    /// A palette's earlier washes, per pigment (glazing, docs/pigments.md): where a site
    /// that dried is wetted again, what had settled on it (px) joins this layer and the
    /// new wash settles over it (the render stacks the two by Kubelka-Munk); empty
    /// without a palette.
    std::vector<Plane> under;
    /// With `under`: 1 where the site's wash has dried since it was last wet, else 0 (a
    /// float plane, not a mask: the fixture's vectorised loops stay all float).
    Plane dried;
    // Paper: grain G, alum A, pinning P and the surface height (Curtis' h, for
    // granulation and dry-brush), all in [0, 1].
    Plane grain, alum, pinning, relief;
    /// The mean of `grain`, derived at the start of every step (Simulation::step) for
    /// the fixture on fibres (fibre_settling()); not saved: it is the planes'.
    float grain_mean = 1;
    // Per-step derived fields (kept for inspection: --aov kappa).
    Plane kappa;
    MaskPlane pinned;     ///< 1 where the site is a pinning site this step
    MaskPlane deposited;  ///< 1 where the pending deposit added water
    /// A moving shot's planes (temporal follow); empty in the thesis' fixed sheet.
    std::optional<Carried> carried;
    /// The shot's own paper where other papers are blended in per object (paper_blend.h)
    /// on a fixed sheet; in follow the carried paper's source is it.
    std::optional<PaperTextures> own_paper;

    /// Makes `carried`: nothing covered, the paper where it lies now (grain ... relief as
    /// the source, each site at its own coordinates).
    void carry_along();
    /// Makes `under`, nothing dried yet (a palette's shots).
    void layer_washes();

    /// Bytes per site of everything State allocates, counted from for_each_plane and
    /// for_each_mask (the same layout the scratch buffers of Simulation add to; see
    /// Simulation::bytes_per_site()).
    static size_t bytes_per_site(Channels channels, bool carried = false);
};

/// Every float plane of a state with its name ("s", "ps.0", "f.3" ...), in one fixed
/// order: the checkpoint's channels, and what the tests compare.
template <typename StateT, typename F> void for_each_plane(StateT& st, F&& f)
{
    const auto numbered = [](const char* name, int i) { return std::string(name) + "." + std::to_string(i); };
    f(std::string("s"), st.s);
    for (int c = 0; c < st.channels.count(); ++c)
        f(numbered("ps", c), st.ps[c]);
    for (int i = 0; i < d2q9::q; ++i)
        f(numbered("f", i), st.f[i]);
    f(std::string("rho"), st.rho);
    f(std::string("ux"), st.ux);
    f(std::string("uy"), st.uy);
    for (int c = 0; c < st.channels.count(); ++c)
        f(numbered("pf", c), st.pf[c]);
    f(std::string("rho_prev"), st.rho_prev);
    f(std::string("rho_trim"), st.rho_trim);
    f(std::string("evaporated"), st.evaporated);
    for (int c = 0; c < st.channels.count(); ++c)
        f(numbered("px", c), st.px[c]);
    for (size_t c = 0; c < st.under.size(); ++c)
        f(numbered("under", int(c)), st.under[c]);
    if (!st.under.empty())
        f(std::string("dried"), st.dried);
    f(std::string("h"), st.h);
    f(std::string("grain"), st.grain);
    f(std::string("alum"), st.alum);
    f(std::string("pinning"), st.pinning);
    f(std::string("relief"), st.relief);
    f(std::string("kappa"), st.kappa);
    if (st.carried) {
        auto& c = *st.carried;
        f(std::string("carried.coverage"), c.coverage);
        f(std::string("carried.paper_x"), c.paper_x);
        f(std::string("carried.paper_y"), c.paper_y);
        f(std::string("carried.next_x"), c.next_x);
        f(std::string("carried.next_y"), c.next_y);
        f(std::string("carried.fade"), c.fade);
        f(std::string("carried.moved_x"), c.moved_x);
        f(std::string("carried.moved_y"), c.moved_y);
        f(std::string("carried.grain"), c.source.grain);
        f(std::string("carried.alum"), c.source.alum);
        f(std::string("carried.pinning"), c.source.pinning);
        f(std::string("carried.relief"), c.source.relief);
    }
    if (st.own_paper) {
        f(std::string("own.grain"), st.own_paper->grain);
        f(std::string("own.alum"), st.own_paper->alum);
        f(std::string("own.pinning"), st.own_paper->pinning);
        f(std::string("own.relief"), st.own_paper->relief);
    }
}

/// The state's byte masks with their names.
template <typename StateT, typename F> void for_each_mask(StateT& st, F&& f)
{
    f(std::string("pinned"), st.pinned);
    f(std::string("deposited"), st.deposited);
}

}  // namespace inkplay::sim

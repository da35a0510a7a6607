#pragma once
// The helpers of the moving shots' tests (sim_warp_test, sim_carry_test,
// sim_follow_deposit_test): planes, carries and a carried disc.

#include "sim/follow/carry.h"
#include "sim_helpers.h"

#include <cmath>
#include <cstring>

namespace inkplay::test {

/// A plane of values that differ at every site (no symmetry hides a wrong index).
inline image::Plane ramp_plane(int w, int h)
{
    image::Plane p(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            p.at(x, y) = 0.25f + 0.01f * x + 0.003f * y * y + 0.1f * std::sin(0.7f * x * y);
    return p;
}

/// A carry that moves everything by (move_x, move_y) sites from one frame to the next.
inline sim::Carry translation(int w, int h, float move_x, float move_y)
{
    sim::Carry c;
    c.dx = image::Plane(w, h);
    c.dy = image::Plane(w, h);
    c.dx.fill(0.f - move_x); // site (x, y) was at (x - move_x, y - move_y) (and 0 is +0)
    c.dy.fill(0.f - move_y);
    c.fresh = image::MaskPlane(w, h);
    return c;
}

/// translation() with a slight shear (a fiftieth of a site across the canvas per site):
/// no longer one translation, so the carry stays a bilinear warp (follow/lag.h).
inline sim::Carry sheared(int w, int h, float move_x, float move_y)
{
    sim::Carry c = translation(w, h, move_x, move_y);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            c.dx.at(x, y) += 0.002f * float(y - h / 2);
    return c;
}

/// A wet, partly settled disc on the default paper, carried along.
inline sim::Simulation wet_disc(int w, int h, int steps = 40)
{
    sim::Simulation sim(w, h, default_params());
    textured_paper(sim);
    sim.deposit(disc_stamp(w, h, w / 2.f, h / 2.f, 9, 2.f));
    for (int i = 0; i < steps; ++i)
        sim.step();
    sim.mutable_state().carry_along();
    return sim;
}

/// Every amount of constituent k on the paper: surface, flow and fixed.
inline double amount(const sim::State& st, int k)
{
    double total = 0;
    for (int y = 0; y < st.height(); ++y)
        for (int x = 0; x < st.width(); ++x)
            total += double(st.ps[k].at(x, y)) * st.s.at(x, y) + double(st.pf[k].at(x, y)) * st.rho.at(x, y) +
                     st.px[k].at(x, y);
    return total;
}

inline bool same_bits(const image::Plane& a, const image::Plane& b)
{
    for (int y = 0; y < a.height(); ++y)
        if (std::memcmp(a.row(y), b.row(y), sizeof(float) * size_t(a.width())) != 0)
            return false;
    return true;
}

}  // namespace inkplay::test

#pragma once
// Builders shared by the sim/ tests: parameters from the table's defaults, stamps,
// and sums over planes (in a fixed order).

#include "app/ink_params.h"
#include "config/param_set.h"
#include "sim/paper/paper.h"
#include "sim/simulation.h"

#include <cmath>

namespace inkplay::test {

/// The shipped defaults, exactly as a run without a config file gets them (the
/// default paper preset included).
/// The defaults, with the thesis' ink (no palette): the model's own tests are on the ink
/// every palette builds on; a palette's pigments have tests of their own.
inline sim::InkParams default_params() { return app::ink_params(config::resolve_params("", {"pigments=none"})); }

/// A disc of water `water` carrying ink of concentration `ink` (and glue `glue`).
inline sim::Stamp disc_stamp(int w, int h, float cx, float cy, float radius, float water, float ink = 0.6f,
                             float glue = 0.3f)
{
    sim::Stamp s(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float d = std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy));
            const float a = std::fmin(std::fmax(radius - d + 0.5f, 0.f), 1.f);
            s.water.at(x, y) = a * water;
            for (int c = 0; c < 3; ++c)
                s.conc[c].at(x, y) = ink;
            s.conc[3].at(x, y) = glue;
            s.conc[4].at(x, y) = a;
        }
    return s;
}

/// disc_stamp's disc for another number of pigments: each pigment at the ink's
/// concentration, then glue and alpha.
inline sim::Stamp disc_stamp_with(sim::Channels channels, int w, int h, float cx, float cy, float radius, float water)
{
    const sim::Stamp disc = disc_stamp(w, h, cx, cy, radius, water);
    sim::Stamp s(w, h, channels);
    s.water = disc.water;
    for (int c = 0; c < channels.pigments; ++c)
        s.conc[c] = disc.conc[0];
    s.conc[channels.glue()] = disc.conc[3];
    if (channels.alpha_pigment)
        s.conc[channels.alpha()] = disc.conc[4];
    return s;
}

/// Uniform paper: every site alike, so nothing breaks the symmetry of a disc.
inline void uniform_paper(sim::Simulation& sim, float grain = 0.5f)
{
    const int w = sim.state().width(), h = sim.state().height();
    sim::PaperTextures paper{image::Plane(w, h), image::Plane(w, h), image::Plane(w, h), image::Plane(w, h)};
    paper.grain.fill(grain);
    paper.relief.fill(0.5f);  // (evaporation as epsilon_s everywhere)
    sim.set_paper(std::move(paper));
}

/// The default paper, generated from `seed`.
inline void textured_paper(sim::Simulation& sim, std::uint64_t seed = 7)
{
    const int w = sim.state().width(), h = sim.state().height();
    sim.set_paper(sim::generate_paper(w, h, seed, app::paper_recipe(config::resolve_params("", {}))));
}

inline double sum(const image::Plane& p)
{
    double total = 0;
    for (int y = 0; y < p.height(); ++y)
        for (int x = 0; x < p.width(); ++x)
            total += p.at(x, y);
    return total;
}

inline int count_above(const image::Plane& p, float threshold)
{
    int n = 0;
    for (int y = 0; y < p.height(); ++y)
        for (int x = 0; x < p.width(); ++x)
            n += p.at(x, y) > threshold;
    return n;
}

}  // namespace inkplay::test

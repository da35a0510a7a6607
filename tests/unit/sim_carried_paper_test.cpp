// A moving shot's paper (sim/follow/carried_paper.h): the textures sampled at each site's
// carried coordinates.

#include "sim/follow/carried_paper.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

using namespace inkplay;

namespace {

/// A periodic texture whose texels all differ (no symmetry hides a wrong tap).
image::Plane texture(int w, int h, float seed)
{
    image::Plane t(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            t.at(x, y) = 0.5f + 0.4f * std::sin(seed + 0.37f * x + 1.3f * y + 0.011f * x * y);
    return t;
}

/// The bilinear value of `t` at (px, py), the texture repeating: the four texels around
/// the position (wrapped) and the fractions past the lower ones, site by site.
float periodic_bilinear(const image::Plane& t, float px, float py)
{
    const float fx = std::floor(px), fy = std::floor(py);
    const int w = t.width(), h = t.height();
    const int x0 = ((int(fx) % w) + w) % w, y0 = ((int(fy) % h) + h) % h;
    const int x1 = (x0 + 1) % w, y1 = (y0 + 1) % h;
    const float f = px - fx, g = py - fy;
    const float a = t.at(x0, y0), b = t.at(x1, y0), c = t.at(x0, y1), d = t.at(x1, y1);
    const float top = a + f * (b - a), bottom = c + f * (d - c);
    return top + g * (bottom - top);
}

/// The sites whose sampled value, of any of the four textures (tw x th) sampled on a
/// w x h canvas at the coordinates of a camera turning by `angle` and zooming by
/// `zoom`, is not its own periodic bilinear value; with `mixed`, a stretch of jittered
/// coordinates (gathered) and one of whole numbers (fractions 0) too.
int sites_off_their_taps(int tw, int th, int w, int h, float angle, float zoom, bool mixed)
{
    sim::PaperTextures paper{texture(tw, th, 0.f), texture(tw, th, 1.f), texture(tw, th, 2.f), texture(tw, th, 3.f)};
    sim::Carried c;
    c.paper_x = image::Plane(w, h);
    c.paper_y = image::Plane(w, h);
    c.fade = image::Plane(w, h); // (nothing fading in)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float px = zoom * (std::cos(angle) * x - std::sin(angle) * y) - 200.f;
            float py = zoom * (std::sin(angle) * x + std::cos(angle) * y) - 30.5f;
            if (mixed && x >= 700 && x < 900) {
                px += 2.5f * std::sin(1.7f * x * (y + 1)); // (not side by side)
                py += 1.5f * std::cos(2.3f * x + y);
            } else if (mixed && x >= 1100) {
                px = float(x - 1150);
                py = float(y - 10);
            }
            c.paper_x.at(x, y) = px;
            c.paper_y.at(x, y) = py;
        }
    std::array<image::Plane, 4> out = {image::Plane(w, h), image::Plane(w, h), image::Plane(w, h), image::Plane(w, h)};
    sim::sample_paper(c, paper, {&out[0], &out[1], &out[2], &out[3]});
    const image::Plane* source[4] = {&paper.grain, &paper.alum, &paper.pinning, &paper.relief};
    int wrong = 0;
    for (int t = 0; t < 4; ++t)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float want = periodic_bilinear(*source[t], c.paper_x.at(x, y), c.paper_y.at(x, y));
                wrong += std::memcmp(&want, &out[t].at(x, y), sizeof want) != 0;
            }
    return wrong;
}

} // namespace

TEST_CASE("the_carried_paper_is_sampled_at_every_site_as_its_own_periodic_taps_give")
{
    // Textures smaller than the canvas, so that rows wrap around them; a row longer than
    // the sampler's blocks; coordinates of a turning, zooming camera (runs side by side,
    // broken where a zoom skips or repeats a texel), then a stretch of jittered ones
    // (gathered), then whole numbers (fractions 0), all crossing 0 into negative ones.
    CHECK(sites_off_their_taps(97, 61, 1300, 23, 0.03f, 1.07f, true) == 0);
    // A slow turn and zoom on a wider texture: runs side by side of hundreds of sites
    // (many vectors each), ending at a wrap or at a block's end.
    CHECK(sites_off_their_taps(301, 61, 1300, 23, 0.001f, 1.002f, false) == 0);
}

#include "sim/follow/lag.h"

#include "image/subsite_shift.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace inkplay::sim {

namespace {

/// The least and the greatest of each motion component over the sites that carry
/// something (not fresh), in a fixed order (the same for any thread count); empty:
/// every site is fresh.
struct Range {
    float lo[2] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
    float hi[2] = {-std::numeric_limits<float>::max(), -std::numeric_limits<float>::max()};
    bool any = false;
};

Range motion_range(const Carry& carry)
{
    const int w = carry.dx.width(), h = carry.dx.height();
    std::vector<Range> rows(static_cast<size_t>(h));
    parallel_for_index(size_t(h), [&](size_t yi) {
        const int y = int(yi);
        const float* d[2] = {carry.dx.row(y), carry.dy.row(y)};
        const std::uint8_t* fresh = carry.fresh.empty() ? nullptr : carry.fresh.row(y);
        Range& r = rows[yi];
        for (int x = 0; x < w; ++x) {
            if (fresh && fresh[x])
                continue;
            r.any = true;
            for (int k = 0; k < 2; ++k) {
                r.lo[k] = std::min(r.lo[k], d[k][x]);
                r.hi[k] = std::max(r.hi[k], d[k][x]);
            }
        }
    });
    Range all;
    for (const Range& r : rows) {
        all.any |= r.any;
        for (int k = 0; k < 2; ++k) {
            all.lo[k] = std::min(all.lo[k], r.lo[k]);
            all.hi[k] = std::max(all.hi[k], r.hi[k]);
        }
    }
    return all;
}

} // namespace

bool move_by_whole_sites(Carried& carried, Carry& carry, const CarryRules& rules)
{
    const double before[2] = {carried.lag[0], carried.lag[1]};
    if (rules.paper == PaperFollow::screen && before[0] == 0 && before[1] == 0)
        return false;
    const Range r = motion_range(carry);
    const bool translation = rules.paper != PaperFollow::screen && r.any && r.hi[0] - r.lo[0] <= kSameMotion &&
                             r.hi[1] - r.lo[1] <= kSameMotion;
    if (!translation && before[0] == 0 && before[1] == 0)
        return false; // a carry as before
    // Site x holds the screen's x + lag: it was at the screen's x + lag' + d a frame
    // ago, which is the site x + d + lag' - lag then. A translation t moves it by the
    // whole sites n = round(t - lag), and lag' = n - t + lag is at most half a site.
    double after[2] = {0, 0}, whole[2] = {0, 0};
    if (translation)
        for (int k = 0; k < 2; ++k) {
            const double t = 0.5 * (double(r.lo[k]) + double(r.hi[k]));
            whole[k] = std::floor(t - before[k] + 0.5);
            after[k] = whole[k] - t + before[k];
        }
    carried.moved_x = carry.dx;
    carried.moved_y = carry.dy;
    const float gain[2] = {float(after[0] - before[0]), float(after[1] - before[1])};
    const int w = carry.dx.width(), h = carry.dx.height();
    parallel_for_index(size_t(h), [&](size_t yi) {
        const int y = int(yi);
        float* d[2] = {carry.dx.row(y), carry.dy.row(y)};
        for (int k = 0; k < 2; ++k)
            for (int x = 0; x < w; ++x)
                d[k][x] = translation ? float(whole[k]) : d[k][x] + gain[k];
    });
    // The camera's map, screen now -> screen a frame ago, as one of sites: p -> camera(p
    // + lag') - lag.
    Affine& m = carry.camera;
    m.m[0] += m.m[1] * after[0] + m.m[2] * after[1] - before[0];
    m.m[3] += m.m[4] * after[0] + m.m[5] * after[1] - before[1];
    carried.lag[0] = after[0];
    carried.lag[1] = after[1];
    carry.sampler.reset(); // (made for the offsets as they were)
    return true;
}

void screen_to_sites(const Carried& carried, const std::vector<Plane*>& planes)
{
    image::shift_by_fraction(planes, carried.lag[0], carried.lag[1]);
}

void sites_to_screen(const Carried& carried, const std::vector<Plane*>& planes)
{
    image::shift_by_fraction(planes, -carried.lag[0], -carried.lag[1]);
}

Plane on_screen(const Carried& carried, const Plane& sites)
{
    return image::shifted_by_fraction(sites, -carried.lag[0], -carried.lag[1]);
}

} // namespace inkplay::sim

#include "image/subsite_shift.h"

#include "image/parallel.h"

#include <algorithm>
#include <cmath>

namespace inkplay::image {

namespace {

/// The four taps of a sample `shift` past pixel i: pixels i + first .. i + first + 3,
/// with Catmull-Rom's weights at t, the fraction past the second of them.
struct Taps {
    int first;
    float w[4];
};

Taps cubic_taps(double shift)
{
    const double whole = std::floor(shift), t = shift - whole;
    Taps taps;
    taps.first = int(whole) - 1;
    taps.w[0] = float(((-0.5 * t + 1.0) * t - 0.5) * t);
    taps.w[1] = float((1.5 * t - 2.5) * t * t + 1.0);
    taps.w[2] = float(((-1.5 * t + 2.0) * t + 0.5) * t);
    taps.w[3] = float((0.5 * t - 0.5) * t * t);
    return taps;
}

/// The sample from four values a .. d (taps 0 .. 3), limited to the two it falls
/// between.
inline float limited(const Taps& taps, float a, float b, float c, float d)
{
    const float v = taps.w[0] * a + taps.w[1] * b + taps.w[2] * c + taps.w[3] * d;
    return std::clamp(v, std::min(b, c), std::max(b, c));
}

/// Row y of `out`: row y of `in` sampled along x.
void along_x(const Plane& in, Plane& out, const Taps& taps, int y)
{
    const int w = in.width();
    const float* src = in.row(y);
    float* dst = out.row(y);
    auto at = [&](int x) { return src[std::clamp(x, 0, w - 1)]; };
    // (the interior without clamping: every tap inside)
    const int x0 = std::clamp(-taps.first, 0, w), x1 = std::clamp(w - taps.first - 3, x0, w);
    for (int x = 0; x < x0; ++x)
        dst[x] = limited(taps, at(x + taps.first), at(x + taps.first + 1), at(x + taps.first + 2), at(x + taps.first + 3));
    const float* s = src + taps.first;
    for (int x = x0; x < x1; ++x)
        dst[x] = limited(taps, s[x], s[x + 1], s[x + 2], s[x + 3]);
    for (int x = x1; x < w; ++x)
        dst[x] = limited(taps, at(x + taps.first), at(x + taps.first + 1), at(x + taps.first + 2), at(x + taps.first + 3));
}

/// Row y of `out`: `in` sampled along y at row y.
void along_y(const Plane& in, Plane& out, const Taps& taps, int y)
{
    const int w = in.width(), h = in.height();
    const float* r[4];
    for (int k = 0; k < 4; ++k)
        r[k] = in.row(std::clamp(y + taps.first + k, 0, h - 1));
    float* dst = out.row(y);
    for (int x = 0; x < w; ++x)
        dst[x] = limited(taps, r[0][x], r[1][x], r[2][x], r[3][x]);
}

}  // namespace

Plane shifted_by_fraction(const Plane& plane, double dx, double dy)
{
    if (dx == 0 && dy == 0)
        return plane;
    const int w = plane.width(), h = plane.height();
    const Taps tx = cubic_taps(dx), ty = cubic_taps(dy);
    Plane across(w, h, Plane::Uninitialized{});
    Plane result(w, h, Plane::Uninitialized{});
    parallel_for_index(size_t(h), [&](size_t y) { along_x(plane, across, tx, int(y)); });
    parallel_for_index(size_t(h), [&](size_t y) { along_y(across, result, ty, int(y)); });
    return result;
}

void shift_by_fraction(const std::vector<Plane*>& planes, double dx, double dy)
{
    if (dx == 0 && dy == 0)
        return;
    for (Plane* plane : planes)
        *plane = shifted_by_fraction(*plane, dx, dy);
}

}  // namespace inkplay::image

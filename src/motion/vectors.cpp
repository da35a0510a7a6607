#include "motion/vectors.h"

#include "image/vector_clones.h"
#include "sim/follow/warp.h"

#include <cmath>
#include <memory>

namespace inkplay::motion {

using sim::Field;
using sim::MaskPlane;
using sim::Plane;

namespace {

/// The forward/backward check of one row (carry_between): a site is fresh where the
/// vectors found at its source do not lead back to it within the tolerance.
/// Branch-free, in a kernel of its own: it vectorises.
INKPLAY_VECTOR_CLONES
void mark_mismatches(const float* bxs, const float* bys, const float* exs, const float* eys, float sign,
                     float tolerance, int width, std::uint8_t* fresh)
{
#pragma GCC ivdep
    for (int x = 0; x < width; ++x) {
        const float bx = bxs[x], by = bys[x], ex = exs[x], ey = eys[x];
        const float mx = bx + sign * ex, my = by + sign * ey;
        const float allowed = tolerance + 0.25f * std::sqrt(bx * bx + by * by);
        // NaN: from outside the canvas, where the sampler leaves it fresh anyway
        fresh[x] = std::uint8_t(int(ex == ex) & int(mx * mx + my * my > allowed * allowed));
    }
}

/// The vectors of one direction in sites, y down.
Field decode_field(Plane x, Plane y, bool negate_x, bool negate_y, const Convention& c, const Plane* alpha)
{
    const float sx = (negate_x ? -1.f : 1.f) * c.scale, sy = (negate_y ? -1.f : 1.f) * c.scale * (c.y_up ? -1.f : 1.f);
    sim::parallel_for_index(size_t(x.height()), [&](size_t yi) {
        const int row = int(yi);
        for (int i = 0; i < x.width(); ++i) {
            float k = 1.f;
            if (alpha) {
                const float a = alpha->at(i, row);
                k = a > 1e-6f ? 1.f / a : 0.f;
            }
            x.at(i, row) *= sx * k;
            y.at(i, row) *= sy * k;
        }
    });
    return {std::move(x), std::move(y)};
}

/// `field` at each site's source, by the sampler of the backward vectors b (p + b(p));
/// NaN where that is outside the canvas.
Field sample_at_sources(const Field& field, const sim::Sampler& s)
{
    Field out{Plane(field.dx.width(), field.dx.height(), Plane::Uninitialized{}),
              Plane(field.dx.width(), field.dx.height(), Plane::Uninitialized{})};
    sim::warp({sim::WarpJob{&field.dx, &out.dx, NAN}, sim::WarpJob{&field.dy, &out.dy, NAN}}, s); // (one pass)
    return out;
}

Field sample_at_sources(const Field& field, const Field& backward)
{
    return sample_at_sources(field, sim::Sampler(backward.dx, backward.dy, MaskPlane()));
}

} // namespace

sim::FrameVectors decode(std::vector<Plane> read, const Channels& ch, const Convention& c, const Plane* alpha)
{
    sim::FrameVectors v;
    v.forward = c.forward;
    const Plane* premultiplied_by = c.premultiplied ? alpha : nullptr;
    v.primary = decode_field(std::move(read[0]), std::move(read[1]), ch.negate_x, ch.negate_y, c, premultiplied_by);
    if (ch.reverse && read.size() >= 4)
        v.reverse = decode_field(std::move(read[2]), std::move(read[3]), ch.negate_reverse_x, ch.negate_reverse_y, c,
                                 premultiplied_by);
    return v;
}

namespace {

/// The nearest content site of every site (within `margin`), by a two-pass chamfer
/// distance transform (steps of 1 and sqrt 2): its index, or -1.
std::vector<long long> nearest_content(const Plane& alpha, float margin)
{
    const int w = alpha.width(), h = alpha.height();
    std::vector<float> distance(size_t(w) * h, INFINITY);
    std::vector<long long> nearest(size_t(w) * h, -1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (alpha.at(x, y) >= 0.5f) {
                distance[size_t(y) * w + x] = 0.f;
                nearest[size_t(y) * w + x] = (long long)y * w + x;
            }
    constexpr float diagonal = 1.41421356f;
    auto relax = [&](int x, int y, int nx, int ny, float step) {
        if (nx < 0 || ny < 0 || nx >= w || ny >= h)
            return;
        const size_t k = size_t(y) * w + x, n = size_t(ny) * w + nx;
        if (distance[n] + step < distance[k]) {
            distance[k] = distance[n] + step;
            nearest[k] = nearest[n];
        }
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            relax(x, y, x - 1, y, 1.f);
            relax(x, y, x - 1, y - 1, diagonal);
            relax(x, y, x, y - 1, 1.f);
            relax(x, y, x + 1, y - 1, diagonal);
        }
    for (int y = h - 1; y >= 0; --y)
        for (int x = w - 1; x >= 0; --x) {
            relax(x, y, x + 1, y, 1.f);
            relax(x, y, x + 1, y + 1, diagonal);
            relax(x, y, x, y + 1, 1.f);
            relax(x, y, x - 1, y + 1, diagonal);
        }
    for (size_t k = 0; k < nearest.size(); ++k)
        if (distance[k] > margin)
            nearest[k] = -1;
    return nearest;
}

void take_nearest(Field& f, const std::vector<long long>& nearest)
{
    const int w = f.dx.width(), h = f.dx.height();
    const Field from = f;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const long long n = nearest[size_t(y) * w + x];
            if (n >= 0) {
                f.dx.at(x, y) = from.dx.at(int(n % w), int(n / w));
                f.dy.at(x, y) = from.dy.at(int(n % w), int(n / w));
            }
        }
}

} // namespace

void extend_into_empty(sim::FrameVectors& v, const Plane& alpha, float margin)
{
    if (margin <= 0.f)
        return;
    const std::vector<long long> nearest = nearest_content(alpha, margin);
    take_nearest(v.primary, nearest);
    if (v.reverse)
        take_nearest(*v.reverse, nearest);
}

Field velocity_of(const sim::FrameVectors& v)
{
    Field out = v.primary;
    if (!v.forward) // it came from p + b: it goes the other way
        for (Plane* p : {&out.dx, &out.dy})
            for (int y = 0; y < p->height(); ++y)
                for (int x = 0; x < p->width(); ++x)
                    p->at(x, y) = -p->at(x, y);
    return out;
}

Field invert(const Field& forward)
{
    Field b = forward;
    for (Plane* p : {&b.dx, &b.dy})
        for (int y = 0; y < p->height(); ++y)
            for (int x = 0; x < p->width(); ++x)
                p->at(x, y) = -p->at(x, y);
    for (int iteration = 0; iteration < 6; ++iteration) {
        const Field f = sample_at_sources(forward, b);
        for (int y = 0; y < b.dx.height(); ++y)
            for (int x = 0; x < b.dx.width(); ++x)
                if (!std::isnan(f.dx.at(x, y))) { // (outside the canvas: the last estimate stays)
                    b.dx.at(x, y) = -f.dx.at(x, y);
                    b.dy.at(x, y) = -f.dy.at(x, y);
                }
    }
    return b;
}

std::optional<sim::Carry> carry_between(const sim::FrameVectors* previous, const sim::FrameVectors& current,
                                        float tolerance)
{
    // Where each site of frame n was in frame n-1.
    std::optional<Field> backward;
    if (!current.forward)
        backward = current.primary;
    else if (current.reverse)
        backward = *current.reverse;
    else if (previous)
        backward = invert(previous->primary);
    if (!backward)
        return std::nullopt;
    sim::Carry carry;
    const int w = backward->dx.width(), h = backward->dx.height();
    carry.fresh = MaskPlane(w, h);
    if (previous) {
        // The check: frame n-1's forward vectors at the source lead back here; or
        // without them, the source's own backward vectors are this site's.
        const Field* forward_before = previous->forward   ? &previous->primary
                                      : previous->reverse ? &*previous->reverse
                                                          : nullptr;
        // (by the sampler of the backward vectors, which then carries the state)
        auto sampler = std::make_shared<sim::Sampler>(backward->dx, backward->dy, MaskPlane());
        const Field expected = sample_at_sources(forward_before ? *forward_before : previous->primary, *sampler);
        const float sign = forward_before ? 1.f : -1.f; // b + f = 0, or b - b_before = 0
        sim::parallel_for_index(size_t(h), [&](size_t yi) {
            const int y = int(yi);
            mark_mismatches(backward->dx.row(y), backward->dy.row(y), expected.dx.row(y), expected.dy.row(y), sign,
                            tolerance, w, carry.fresh.row(y));
        });
        sampler->leave_fresh(carry.fresh);
        carry.sampler = std::move(sampler);
    }
    carry.camera = fit_camera(*backward, carry.fresh);
    carry.dx = std::move(backward->dx);
    carry.dy = std::move(backward->dy);
    return carry;
}

namespace {

struct Sums {
    double n = 0, px = 0, py = 0, qx = 0, qy = 0, pp = 0, pq = 0, cross = 0;
};

/// Sites of the fit: one in kFitStep along each axis (one in 16: some 130,000 at HD, for
/// four unknowns).
constexpr int kFitStep = 4;

/// Least squares of q = s R p + t over the sites `use_site` keeps, in one pass: the sums
/// of p, q and their products about the canvas' centre (coordinates of at most half the
/// canvas: the centred moments below lose no digits that matter), by rows in a fixed
/// order (the same bits for any thread count).
template <typename Use> sim::Affine fit_similarity(const Field& b, Use&& use_site)
{
    const int w = b.dx.width(), h = b.dx.height();
    const double ox = 0.5 * w, oy = 0.5 * h;
    std::vector<Sums> rows(static_cast<size_t>(h + kFitStep - 1) / kFitStep);
    sim::parallel_for_index(rows.size(), [&](size_t r) {
        const int y = int(r) * kFitStep;
        Sums s;
        for (int x = 0; x < w; x += kFitStep)
            if (use_site(x, y)) {
                const double px = x - ox, py = y - oy;
                const double qx = x + double(b.dx.at(x, y)) - ox, qy = y + double(b.dy.at(x, y)) - oy;
                s.n += 1;
                s.px += px, s.py += py, s.qx += qx, s.qy += qy;
                s.pp += px * px + py * py;
                s.pq += px * qx + py * qy;
                s.cross += px * qy - py * qx;
            }
        rows[r] = s;
    });
    Sums t;
    for (const Sums& r : rows) {
        t.n += r.n, t.px += r.px, t.py += r.py, t.qx += r.qx, t.qy += r.qy;
        t.pp += r.pp, t.pq += r.pq, t.cross += r.cross;
    }
    if (t.n < 3)
        return {};
    // The centred moments; the means back in the canvas' coordinates. (Vectors that are
    // all zero give q = p, the same bits in every sum: a = 1, c = 0 and no shift exactly.)
    const double cpx = t.px / t.n, cpy = t.py / t.n, cqx = t.qx / t.n, cqy = t.qy / t.n;
    const double pp = t.pp - t.n * (cpx * cpx + cpy * cpy);
    const double pq = t.pq - t.n * (cpx * cqx + cpy * cqy);
    const double cross = t.cross - t.n * (cpx * cqy - cpy * cqx);
    if (!(pp > 0))
        return {};
    const double a = pq / pp, c = cross / pp;
    const double mpx = cpx + ox, mpy = cpy + oy, mqx = cqx + ox, mqy = cqy + oy;
    sim::Affine fit;
    fit.m[1] = a, fit.m[2] = -c, fit.m[4] = c, fit.m[5] = a;
    fit.m[0] = mqx - (a * mpx - c * mpy);
    fit.m[3] = mqy - (c * mpx + a * mpy);
    return fit;
}

} // namespace

sim::Affine fit_camera(const Field& backward, const MaskPlane& fresh)
{
    auto usable = [&](int x, int y) {
        return !fresh.at(x, y) && std::isfinite(backward.dx.at(x, y)) && std::isfinite(backward.dy.at(x, y));
    };
    const sim::Affine first = fit_similarity(backward, usable);
    auto close_to_first = [&](int x, int y) {
        if (!usable(x, y))
            return false;
        const double bx = backward.dx.at(x, y), by = backward.dy.at(x, y);
        const double ex = first.x(x, y) - (x + bx), ey = first.y(x, y) - (y + by);
        const double allowed = 1.0 + 0.1 * std::sqrt(bx * bx + by * by);
        return ex * ex + ey * ey <= allowed * allowed;
    };
    return fit_similarity(backward, close_to_first);
}

} // namespace inkplay::motion

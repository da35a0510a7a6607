#include "sim/paper/paper.h"

#include "sim/exp_log.h"
#include "sim/math.h"
#include "sim/planes.h"
#include "sim/rng.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace inkplay::sim {

namespace {

// Random streams (rng.h), one per use, so that no two draw the same numbers.
constexpr std::uint64_t kFibreStream = 0xf1b0;
constexpr std::uint64_t kFinesStream = 0xf1e5;
constexpr std::uint64_t kFlocStream = 0xf10c;
constexpr std::uint64_t kFeltStream = 0xfe17;
constexpr std::uint64_t kAlumStream = 0xa1;
constexpr int kRowsPerBand = 16;
constexpr float kPi = 3.14159265f;

template <typename F> void for_each_band(int height, F&& band)
{
    const int bands = (height + kRowsPerBand - 1) / kRowsPerBand;
    parallel_for_index(size_t(bands), [&](size_t b) {
        const int y0 = int(b) * kRowsPerBand;
        band(y0, std::min(height, y0 + kRowsPerBand));
    });
}

int wrap(int v, int n) { return ((v % n) + n) % n; }

/// cos and sin of t in [-pi, pi] from a polynomial (libm's may differ between
/// machines; the paper must not).
void cos_sin(float t, float& c, float& s)
{
    // Reduce to [-pi/2, pi/2] (cos changes sign), then Taylor series to the 11th power.
    float sign = 1.f;
    if (t > 0.5f * kPi) {
        t -= kPi;
        sign = -1.f;
    } else if (t < -0.5f * kPi) {
        t += kPi;
        sign = -1.f;
    }
    const float t2 = t * t;
    s = sign * t * (1.f - t2 / 6.f * (1.f - t2 / 20.f * (1.f - t2 / 42.f * (1.f - t2 / 72.f * (1.f - t2 / 110.f)))));
    c = sign * (1.f - t2 / 2.f * (1.f - t2 / 12.f * (1.f - t2 / 30.f * (1.f - t2 / 56.f * (1.f - t2 / 90.f)))));
}

/// A standard normal number, near enough for fibre lengths: the Irwin-Hall sum of
/// four uniform numbers, scaled to unit variance.
float normal(std::uint64_t seed, std::int64_t x, std::int64_t y, std::uint64_t stream)
{
    float sum = 0.f;
    for (std::uint64_t k = 0; k < 4; ++k)
        sum += random01(seed, x, y, stream + k);
    return (sum - 2.f) * 1.7320508f;
}

/// A Poisson number of mean `mean`: by inversion of its distribution function up to
/// a mean of 30, beyond it (where e^-mean underflows) rounded from a normal number.
int poisson(std::uint64_t seed, std::int64_t x, std::int64_t y, std::uint64_t stream, float mean)
{
    if (mean > 30.f)
        return std::max(0, int(std::floor(mean + std::sqrt(mean) * normal(seed, x, y, stream) + 0.5f)));
    const float u = random01(seed, x, y, stream);
    int count = 0;
    float p = exp2_exact_everywhere(-mean * 1.442695f), cumulative = p;
    while (u > cumulative && count < 200) {
        ++count;
        p *= mean / float(count);
        cumulative += p;
    }
    return count;
}

/// Periodic value noise in [0, 1] over a width x height canvas: random values on a
/// lattice of about `scale` sites that divides the canvas, smoothly interpolated,
/// `octaves` of halving scale and amplitude. A function of the position as a share of
/// the canvas, so that the same paper at another resolution has the same noise.
class PeriodicNoise {
public:
    PeriodicNoise(int width, int height, std::uint64_t seed, std::uint64_t stream, float scale, int octaves)
        : m_width(float(width)), m_height(float(height)), m_seed(seed), m_stream(stream), m_octaves(octaves)
    {
        for (int o = 0; o < octaves && o < kOctaves; ++o) {
            const float s = std::max(scale / float(1 << o), 2.f);
            m_nx[o] = std::max(1, int(float(width) / s + 0.5f));
            m_ny[o] = std::max(1, int(float(height) / s + 0.5f));
        }
    }
    /// At the site position (x, y), in sites (not necessarily whole).
    float at(float x, float y) const
    {
        float value = 0.f, amplitude = 0.f, a = 1.f;
        for (int o = 0; o < m_octaves && o < kOctaves; ++o) {
            const float u = x * float(m_nx[o]) / m_width, v = y * float(m_ny[o]) / m_height;
            const int i = int(std::floor(u)), j = int(std::floor(v));
            const float tx = smoothstep(0.f, 1.f, u - float(i)), ty = smoothstep(0.f, 1.f, v - float(j));
            auto lattice = [&](int ii, int jj) {
                return random01(m_seed, wrap(ii, m_nx[o]), wrap(jj, m_ny[o]), m_stream + std::uint64_t(o));
            };
            const float top = lerpf(lattice(i, j), lattice(i + 1, j), tx);
            const float bottom = lerpf(lattice(i, j + 1), lattice(i + 1, j + 1), tx);
            value += a * lerpf(top, bottom, ty);
            amplitude += a;
            a *= 0.5f;
        }
        return value / amplitude;
    }

private:
    static constexpr int kOctaves = 4;
    float m_width, m_height;
    std::uint64_t m_seed, m_stream;
    int m_octaves;
    int m_nx[kOctaves] = {}, m_ny[kOctaves] = {};
};

/// The cells of a periodic grid over the canvas, about `size` sites a side (at least
/// one a side, dividing the canvas), for things placed at random in each: a band of
/// rows [y0, y1) visits the cells whose things can reach it (those of its rows and
/// the next ones), each once.
struct CellGrid {
    int cells_x, cells_y;
    float cell_w, cell_h;
    CellGrid(int width, int height, float size)
        : cells_x(std::max(1, int(float(width) / std::max(size, 4.f)))),
          cells_y(std::max(1, int(float(height) / std::max(size, 4.f)))),
          cell_w(float(width) / float(cells_x)), cell_h(float(height) / float(cells_y))
    {
    }
    /// f(cx, cy, kx, ky, near): cy unwrapped (where to place), (kx, ky) the cell's
    /// random key; `near`: the cell is placed next to the band (else, on a canvas of
    /// few cells, every cell once, anywhere: every sample's row wraps).
    template <typename F> void for_band(int y0, int y1, F&& f) const
    {
        int first = int(std::floor(float(y0) / cell_h)) - 1, last = int(float(y1 - 1) / cell_h) + 1;
        const bool near = last - first + 1 < cells_y;
        if (!near)
            first = 0, last = cells_y - 1;
        for (int cy = first; cy <= last; ++cy)
            for (int cx = 0; cx < cells_x; ++cx)
                f(cx, cy, cx, wrap(cy, cells_y), near);
    }
};

/// A set of segments laid over the canvas: the fibres, or the fines.
struct SegmentSet {
    std::uint64_t stream;
    float density;          ///< segments per site^2 (before the formation)
    float median_length;    ///< sites
    float length_spread;    ///< log-normal sigma
    float intensity;        ///< how much one segment adds per site it crosses (its width)
    float alignment, direction;
    const PeriodicNoise* formation;  ///< the density's factor (mean about 1), or nullptr
    float formation_strength;
    float curl = 0;         ///< mean curl index (paper.h); 0: straight, even, blunt fragments
};

/// Log-normal sigma of a fibre's width, and of its curl index about the recipe's.
constexpr float kWidthSpread = 0.35f;
constexpr float kCurlSpread = 0.35f;
/// The share of a fibre's length at either end over which it tapers to nothing.
constexpr float kTaper = 0.3f;

/// One segment's draw from its cell's random numbers: where its middle is, its mean
/// heading, length, width factor (mean 1), and the turning of its heading from end to
/// end with how the bend is spread along it.
struct SegmentDraw {
    float mx, my, heading, length, width, turning, bend;
};

/// The random streams of segment k of a cell: 32 of its own (its position, heading,
/// length, width, curl, bend and whether its floc keeps it), apart from the counts'.
std::uint64_t segment_stream(const SegmentSet& set, int k) { return (set.stream << 16) + 32 * std::uint64_t(k); }

SegmentDraw draw_segment(std::uint64_t seed, int kx, int ky, int cx, int cy, int k, const CellGrid& grid,
                         const SegmentSet& set)
{
    const std::uint64_t s = segment_stream(set, k);
    SegmentDraw d;
    d.mx = (float(cx) + random01(seed, kx, ky, s)) * grid.cell_w;
    d.my = (float(cy) + random01(seed, kx, ky, s + 1)) * grid.cell_h;
    const float turn = (random01(seed, kx, ky, s + 2) - 0.5f) * kPi * (1.f - set.alignment);
    d.heading = set.direction + turn;
    d.heading = d.heading > kPi ? d.heading - 2.f * kPi : d.heading < -kPi ? d.heading + 2.f * kPi : d.heading;
    d.length = set.median_length * exp2_exact_everywhere(set.length_spread * normal(seed, kx, ky, s + 3) * 1.442695f);
    d.width = 1.f;
    d.turning = 0.f;
    d.bend = 0.f;
    if (set.curl > 0.f) {
        // Width and curl index log-normal about their means (the width's mean 1).
        d.width = exp2_exact_everywhere((kWidthSpread * normal(seed, kx, ky, s + 7) - 0.5f * kWidthSpread * kWidthSpread)
                                        * 1.442695f);
        const float curl = set.curl * exp2_exact_everywhere(kCurlSpread * normal(seed, kx, ky, s + 11) * 1.442695f);
        // An arc turning by phi has a curl index phi/2 / sin(phi/2) - 1, about phi^2/24.
        d.turning = std::min(std::sqrt(24.f * curl), 1.8f * kPi) * (random01(seed, kx, ky, s + 15) < 0.5f ? -1.f : 1.f);
        d.bend = 2.f * (random01(seed, kx, ky, s + 16) - 0.5f);  // (|bend| <= 1: the curvature keeps its sign)
    }
    return d;
}

/// The sample points of a segment, a quarter site apart along it, and each one's
/// weight: the heading turns as theta(u) = heading + turning/2 (u + bend (u^2 - 1/3)/2)
/// for u from -1 to 1 (the curvature 1 + bend u, so the bend moves along the fibre),
/// the points integrated from it and centred on the middle; a fibre tapers over its
/// ends. The weights sum to intensity x width x length.
void segment_samples(const SegmentDraw& d, float intensity, bool taper, std::vector<float>& px,
                     std::vector<float>& py, std::vector<float>& weight)
{
    const int samples = std::max(1, int(4.f * d.length));
    const float step = d.length / float(samples);
    px.resize(size_t(samples));
    py.resize(size_t(samples));
    weight.resize(size_t(samples));
    float x = 0.f, y = 0.f, sum_x = 0.f, sum_y = 0.f, sum_w = 0.f;
    for (int n = 0; n < samples; ++n) {
        const float u = (float(n) + 0.5f) / float(samples) * 2.f - 1.f;
        float theta = d.heading + 0.5f * d.turning * (u + 0.5f * d.bend * (u * u - 1.f / 3.f));
        while (theta > kPi)
            theta -= 2.f * kPi;
        while (theta < -kPi)
            theta += 2.f * kPi;
        float c, sn;
        cos_sin(theta, c, sn);
        // (half a step before the sample, half after: the path's midpoints)
        x += (n ? 0.5f : 0.f) * step * c;
        y += (n ? 0.5f : 0.f) * step * sn;
        px[size_t(n)] = x;
        py[size_t(n)] = y;
        x += 0.5f * step * c;
        y += 0.5f * step * sn;
        sum_x += px[size_t(n)];
        sum_y += py[size_t(n)];
        weight[size_t(n)] = taper ? smoothstep(0.f, kTaper, 1.f - std::fabs(u)) : 1.f;
        sum_w += weight[size_t(n)];
    }
    const float ox = d.mx - sum_x / float(samples), oy = d.my - sum_y / float(samples);
    const float scale = intensity * d.width * d.length / std::max(sum_w, 1e-6f);
    for (int n = 0; n < samples; ++n) {
        px[size_t(n)] += ox;
        py[size_t(n)] += oy;
        weight[size_t(n)] *= scale;
    }
}

/// The segments of `set` drawn into a density plane: each cell of a periodic grid
/// holds a Poisson number of candidate segments centred in it, no longer than the
/// cell, so that a band of rows needs only the cells next to its own; the formation
/// keeps each with the chance its floc gives at the segment's middle (so flocs are
/// finer than the cells). Each sample point is splatted bilinearly into the four
/// sites around it. Each band adds its segments in cell order, whatever the threads.
float longest_segment(const SegmentSet& set)
{
    return set.median_length * exp2_exact_everywhere(2.f * set.length_spread * 1.442695f);
}

/// f(draw) for each segment a cell keeps, in order.
template <typename F>
void for_each_segment(std::uint64_t seed, int cx, int cy, int kx, int ky, const CellGrid& grid, const SegmentSet& set,
                      F&& f)
{
    // (the formation's factor is at most 2: candidates at twice the mean, kept at half)
    const float most = set.formation ? 2.f : 1.f;
    const int count = poisson(seed, kx, ky, set.stream, most * set.density * grid.cell_w * grid.cell_h);
    const float max_length = std::min(grid.cell_w, grid.cell_h);
    for (int k = 0; k < count; ++k) {
        SegmentDraw d = draw_segment(seed, kx, ky, cx, cy, k, grid, set);
        if (set.formation) {
            const float floc = std::max(0.f, lerpf(1.f, 2.f * set.formation->at(d.mx, d.my), set.formation_strength));
            if (random01(seed, kx, ky, segment_stream(set, k) + 17) * most >= floc)
                continue;
        }
        d.length = std::min(d.length, max_length);
        f(d);
    }
}

Plane draw_segments(int width, int height, std::uint64_t seed, const SegmentSet& set)
{
    const CellGrid grid(width, height, longest_segment(set));
    Plane out(width, height);
    for_each_band(height, [&](int y0, int y1) {
        std::vector<float> px, py, weight;
        grid.for_band(y0, y1, [&](int cx, int cy, int kx, int ky, bool near) {
            for_each_segment(seed, cx, cy, kx, ky, grid, set, [&](const SegmentDraw& d) {
                // Its reach in rows: a band far from it skips it (the cell is placed
                // next to the band: no wrapped copy of its rows reaches it).
                if (near && (d.my + 0.5f * d.length + 1.f < float(y0) || d.my - 0.5f * d.length - 1.f > float(y1)))
                    return;
                segment_samples(d, set.intensity, set.curl > 0.f, px, py, weight);
                for (size_t n = 0; n < px.size(); ++n) {
                    const float sx = px[n] - 0.5f, sy = py[n] - 0.5f;
                    const int ix = int(std::floor(sx)), iy = int(std::floor(sy));
                    const float fx = sx - float(ix), fy = sy - float(iy);
                    for (int dy = 0; dy < 2; ++dy) {
                        const int yy = wrap(iy + dy, height);
                        if (yy < y0 || yy >= y1)
                            continue;
                        float* row = out.row(yy);
                        const float wy = dy ? fy : 1.f - fy;
                        row[wrap(ix, width)] += weight[n] * (1.f - fx) * wy;
                        row[wrap(ix + 1, width)] += weight[n] * fx * wy;
                    }
                }
            });
        });
    });
    return out;
}

/// 1 - exp(-density / reference): the share of a site that segments cover.
void to_coverage(Plane& plane, float reference)
{
    const float k = -1.442695f / reference;
    for_each_band(plane.height(), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            float* row = plane.row(y);
            for (int x = 0; x < plane.width(); ++x)
                row[x] = 1.f - exp2_exact_everywhere(k * row[x]);
        }
    });
}

/// Sizing: dots of `radius` sites, a Poisson number of `density` per site^2 in each
/// cell (about `cell` sites a side, or four radii), each of a random brightness;
/// where dots overlap, the brighter one.
Plane alum_dots(int width, int height, std::uint64_t seed, float density, float radius, float cell)
{
    const CellGrid grid(width, height, std::max(cell, 4.f * radius));
    const float mean_count = density * grid.cell_w * grid.cell_h;
    const float reach = radius + 0.5f;
    Plane out(width, height);
    for_each_band(height, [&](int y0, int y1) {
        grid.for_band(y0, y1, [&](int cx, int cy, int kx, int ky, bool) {
            const int count = poisson(seed, kx, ky, kAlumStream, mean_count);
            for (int k = 0; k < count; ++k) {
                const std::uint64_t s = kAlumStream + 16 + 4 * std::uint64_t(k);
                const float mx = (float(cx) + random01(seed, kx, ky, s)) * grid.cell_w;
                const float my = (float(cy) + random01(seed, kx, ky, s + 1)) * grid.cell_h;
                const float brightness = 0.5f + 0.5f * random01(seed, kx, ky, s + 2);
                for (int y = int(std::floor(my - reach)); y <= int(std::ceil(my + reach)); ++y) {
                    const int yy = wrap(y, height);
                    if (yy < y0 || yy >= y1)
                        continue;
                    for (int x = int(std::floor(mx - reach)); x <= int(std::ceil(mx + reach)); ++x) {
                        const float dx = float(x) + 0.5f - mx, dy = float(y) + 0.5f - my;
                        const float v = brightness * clampf(1.f - std::sqrt(dx * dx + dy * dy) / reach, 0.f, 1.f);
                        float& site = out.row(yy)[wrap(x, width)];
                        site = std::max(site, v);
                    }
                }
            }
        });
    });
    return out;
}

/// The relief: the fibre density softened by a 3x3 box (fibres stand above the
/// voids), mixed with a felt of `felt_size` sites.
Plane make_relief(const Plane& grain, std::uint64_t seed, const PaperRecipe& r)
{
    const int width = grain.width(), height = grain.height();
    const float felt_sites = r.felt_size * r.sites_per_mm();
    const bool felt = r.felt_strength > 0.f && felt_sites >= 2.f;
    const PeriodicNoise felt_noise(width, height, seed, kFeltStream, std::max(felt_sites, 2.f), 3);
    Plane out(width, height, Plane::Uninitialized{});
    for_each_band(height, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < width; ++x) {
                float box = 0.f;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                        box += grain.at(wrap(x + dx, width), wrap(y + dy, height));
                const float fibres = box / 9.f;
                // The felt's bumps: the noise sharpened around its middle.
                const float bumps = felt ? smoothstep(0.2f, 0.8f, felt_noise.at(float(x) + 0.5f, float(y) + 0.5f)) : 0.f;
                out.at(x, y) = felt ? lerpf(fibres, bumps, r.felt_strength) : fibres;
            }
    });
    return out;
}

/// Formation: the density of fibres follows a cloud of flocs.
PeriodicNoise formation_of(int width, int height, std::uint64_t seed, const PaperRecipe& r)
{
    return PeriodicNoise(width, height, seed, kFlocStream, std::max(r.floc_size * r.sites_per_mm(), 2.f), 2);
}

/// The fibres of the grain, in sites.
SegmentSet fibre_set(const PaperRecipe& r, const PeriodicNoise& formation)
{
    const float spm = r.sites_per_mm();
    return {kFibreStream,
            r.fibre_density / (spm * spm),
            r.fibre_length * spm,
            r.fibre_length_spread,
            std::min(1.f, r.fibre_width * spm),  // a site-wide line at most
            r.fibre_alignment,
            r.machine_direction * kPi / 180.f,
            &formation,
            r.floc_strength,
            std::max(r.fibre_curl, 1e-4f)};  // (the grain's fibres always taper)
}

}  // namespace

std::vector<FibrePath> sample_fibres(int width, int height, std::uint64_t seed, const PaperRecipe& r, int count)
{
    const PeriodicNoise formation = formation_of(width, height, seed, r);
    const SegmentSet set = fibre_set(r, formation);
    const CellGrid grid(width, height, longest_segment(set));
    std::vector<FibrePath> fibres;
    grid.for_band(0, height, [&](int cx, int cy, int kx, int ky, bool) {
        for_each_segment(seed, cx, cy, kx, ky, grid, set, [&](const SegmentDraw& d) {
            if (int(fibres.size()) >= count)
                return;
            FibrePath& f = fibres.emplace_back();
            segment_samples(d, set.intensity, true, f.x, f.y, f.weight);
        });
    });
    return fibres;
}

PaperTextures generate_paper(int width, int height, std::uint64_t seed, const PaperRecipe& r)
{
    const float spm = r.sites_per_mm(), area = spm * spm;  // sites per mm, per mm^2
    const float direction = r.machine_direction * kPi / 180.f;
    PaperTextures paper;
    const PeriodicNoise formation = formation_of(width, height, seed, r);
    const SegmentSet fibres = fibre_set(r, formation);
    paper.grain = draw_segments(width, height, seed, fibres);
    // The grain is the share of a site that fibres cover: 1 - exp(-density / d1),
    // d1 about what one fibre adds along its middle (half its width: the bilinear
    // splat spreads it over two sites).
    to_coverage(paper.grain, 0.5f * fibres.intensity);
    // The pinning texture is the paper's resistance to wetting (it raises the pinning
    // threshold, eq. 13): high in the voids, low along the fibres and the fines,
    // which wick, so that a front runs ahead along them and stops between them.
    paper.pinning = draw_segments(width, height, seed,
                                  {kFinesStream, r.fines_density / area, r.fines_length * spm, 0.3f, 1.f,
                                   r.fibre_alignment, direction, &formation, r.floc_strength});
    to_coverage(paper.pinning, 0.5f);  // one fragment: about 0.6 along its middle
    for_each_band(height, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < width; ++x)
                paper.pinning.at(x, y) = 1.f - std::max(paper.pinning.at(x, y), paper.grain.at(x, y));
    });
    paper.alum = alum_dots(width, height, seed, r.alum_density / area, r.alum_size * spm, spm);  // 1 mm cells
    paper.relief = make_relief(paper.grain, seed, r);
    return paper;
}

}  // namespace inkplay::sim

#include "sim/follow/warp.h"

#include "common/error.h"
#include "image/vector_clones.h"
#include "sim/math.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace inkplay::sim {

namespace {

/// One row of a sampler, branch-free (it vectorises): see Sampler.
INKPLAY_VECTOR_CLONES
void sampler_row(const float* dx, const float* dy, const std::uint8_t* fresh, int y, int width, int height,
                 std::int32_t stride, std::int32_t* at, float* fx, float* fy, std::uint8_t* next)
{
    const float last_x = float(width - 1), last_y = float(height - 1);
#pragma GCC ivdep
    for (int x = 0; x < width; ++x) {
        const float sx = float(x) + dx[x], sy = float(y) + dy[x];
        // Inside: at most half a site past the edge (NaN is not), and not fresh.
        const bool reads =
            (sx >= -0.5f) & (sx <= last_x + 0.5f) & (sy >= -0.5f) & (sy <= last_y + 0.5f) & (fresh[x] == 0);
        // Half a site past the edge reads the edge (clamped). (Selects and min/max, not
        // nested `? :`: with those GCC left the AVX2 and AVX-512 clones scalar.)
        const float rx = keep_if(reads, sx), ry = keep_if(reads, sy);
        const float cx = std::min(std::max(rx, 0.f), last_x), cy = std::min(std::max(ry, 0.f), last_y);
        const int x0 = int(cx), y0 = int(cy); // (cx, cy >= 0: truncation is floor)
        const int past = int(sx < 0.f) | int(sx > last_x) | int(sy < 0.f) | int(sy > last_y);
        const int bits = int(x0 + 1 < width) | (int(y0 + 1 < height) << 1) | (past << 2);
        const std::int32_t on = -std::int32_t(reads); // all ones where it reads
        at[x] = ((y0 * stride + x0) & on) | ~on;      // (-1: nothing)
        fx[x] = keep_if(reads, cx - float(x0));
        fy[x] = keep_if(reads, cy - float(y0));
        next[x] = std::uint8_t(bits & on);
    }
}

/// Where `is_fresh` is 1, a row of a sampler reads nothing (sampler_row's values where
/// a site does not read); whether that changed a site that read. Branch-free: it
/// vectorises.
INKPLAY_VECTOR_CLONES
int leave_row_fresh(const std::uint8_t* is_fresh, int width, std::int32_t* at, float* fx, float* fy, std::uint8_t* next)
{
    int any = 0;
#pragma GCC ivdep
    for (int x = 0; x < width; ++x) {
        const bool reads = is_fresh[x] == 0;
        const std::int32_t on = -std::int32_t(reads); // (all ones where it still reads)
        any |= int(!reads) & int(at[x] >= 0);
        at[x] = (at[x] & on) | ~on;
        fx[x] = keep_if(reads, fx[x]);
        fy[x] = keep_if(reads, fy[x]);
        next[x] = std::uint8_t(next[x] & on);
    }
    return any;
}

/// Whether a site reads its pair of sources: it reads, with a neighbour to the right
/// and below (Sampler::next's bits 0 and 1).
[[gnu::always_inline]] inline int reads_pair(std::int32_t at, std::uint8_t next)
{
    return int(at >= 0) & int((next & 3) == 3);
}

/// What find_runs needs of one row of a sampler, branch-free (it vectorises): the least
/// and the greatest offset read (`most` -1: none), and a flag a site for the run scan:
/// `more[x]` site x goes on with a contiguous run (it reads its pair of sources, the
/// one after its left neighbour's), `start[x]` site x can begin a contiguous run of
/// two; each with a last flag past the row that ends any run there.
INKPLAY_VECTOR_CLONES
void run_flags(const std::int32_t* at, const std::uint8_t* next, int width, std::uint8_t* more, std::uint8_t* start,
               std::int32_t& least, std::int32_t& most)
{
    std::int32_t lo = std::numeric_limits<std::int32_t>::max(), hi = -1;
#pragma GCC ivdep
    for (int x = 0; x < width; ++x) {
        const std::int32_t on = -std::int32_t(at[x] >= 0); // (all ones where it reads)
        lo = std::min(lo, (at[x] & on) | (std::numeric_limits<std::int32_t>::max() & ~on));
        hi = std::max(hi, at[x]);
    }
    least = lo, most = hi;
    more[0] = 0; // (the row's first site begins a run)
#pragma GCC ivdep
    for (int x = 1; x < width; ++x)
        more[x] = std::uint8_t(reads_pair(at[x], next[x]) & int(at[x] == at[x - 1] + 1));
#pragma GCC ivdep
    for (int x = 0; x < width - 1; ++x)
        start[x] = std::uint8_t(reads_pair(at[x], next[x]) & int(at[x + 1] == at[x] + 1));
    start[width - 1] = 0;
    more[width] = 0;
    start[width] = 1;
}

} // namespace

Sampler::Sampler(const Plane& dx, const Plane& dy, const MaskPlane& fresh)
    : at(dx.width(), dx.height(), image::PlaneT<std::int32_t>::Uninitialized{}),
      fx(dx.width(), dx.height(), Plane::Uninitialized{}), fy(dx.width(), dx.height(), Plane::Uninitialized{}),
      next(dx.width(), dx.height(), MaskPlane::Uninitialized{}), m_width(dx.width()), m_height(dx.height()),
      m_stride(std::int32_t(dx.stride()))
{
    const std::int32_t stride = m_stride;
    const std::vector<std::uint8_t> nothing_fresh(fresh.empty() ? size_t(m_width) : 0, 0);
    parallel_for_index(size_t(m_height), [&](size_t yi) {
        const int y = int(yi);
        sampler_row(dx.row(y), dy.row(y), fresh.empty() ? nothing_fresh.data() : fresh.row(y), y, m_width, m_height,
                    stride, at.row(y), fx.row(y), fy.row(y), next.row(y));
    });
    find_runs(nullptr);
}

void Sampler::leave_fresh(const MaskPlane& fresh)
{
    if (fresh.empty())
        return;
    std::vector<std::uint8_t> redo(size_t(m_height), 0);
    parallel_for_index(size_t(m_height), [&](size_t yi) {
        const int y = int(yi);
        const std::uint8_t* is_fresh = fresh.row(y);
        if (std::all_of(is_fresh, is_fresh + m_width, [](std::uint8_t f) { return f == 0; }))
            return; // (most rows: as they are)
        redo[yi] = std::uint8_t(leave_row_fresh(is_fresh, m_width, at.row(y), fx.row(y), fy.row(y), next.row(y)));
    });
    find_runs(&redo);
}

void Sampler::find_runs(const std::vector<std::uint8_t>* redo)
{
    // The runs, row by row (each row's own list, then joined in order), and the source
    // rows each row reads.
    std::vector<std::vector<Run>> rows(static_cast<size_t>(m_height));
    if (!redo)
        source_rows.assign(size_t(m_height), {m_height, -1});
    const std::int32_t stride = m_stride;
    parallel_for_index(size_t(m_height), [&](size_t yi) {
        if (redo && !(*redo)[yi]) { // (as they were)
            rows[yi].assign(runs.begin() + row_runs[yi], runs.begin() + row_runs[yi + 1]);
            return;
        }
        source_rows[yi] = {m_height, -1};
        const std::int32_t* a = at.row(int(yi));
        const std::uint8_t* n = next.row(int(yi));
        // A contiguous run from x goes on while its sites' `more` flags are 1; any other
        // run until a site whose `start` flag is 1 (run_flags): each run's end found by
        // memchr, not site by site.
        thread_local std::vector<std::uint8_t> more, start;
        more.resize(size_t(m_width) + 1);
        start.resize(size_t(m_width) + 1);
        std::int32_t least = 0, most = -1;
        run_flags(a, n, m_width, more.data(), start.data(), least, most);
        if (most >= 0)
            source_rows[yi] = {int(least / stride), std::min(int(most / stride) + 1, m_height - 1)};
        std::vector<Run>& out = rows[yi];
        for (int x = 0; x < m_width;) {
            const bool contiguous = reads_pair(a[x], n[x]) != 0;
            const std::uint8_t* flags = contiguous ? more.data() : start.data();
            const void* end = std::memchr(flags + x + 1, contiguous ? 0 : 1, size_t(m_width - x));
            const int e = int(static_cast<const std::uint8_t*>(end) - flags);
            out.push_back({x, e, a[x] - x, contiguous});
            x = e;
        }
    });
    runs.clear();
    row_runs.clear();
    row_runs.reserve(size_t(m_height) + 1);
    for (const auto& r : rows) {
        row_runs.push_back(std::uint32_t(runs.size()));
        runs.insert(runs.end(), r.begin(), r.end());
    }
    row_runs.push_back(std::uint32_t(runs.size()));
}

namespace {

// The kernels of one row of a warp, inlined into warp_group_rows (each of its versions).

[[gnu::always_inline]] inline void warp_row(const float* src, float* out, const std::int32_t* at, const float* fx,
                                            const float* fy, const std::uint8_t* next, int width, std::int32_t stride,
                                            float fresh_value)
{
#pragma GCC ivdep
    for (int x = 0; x < width; ++x) {
        const std::int32_t i = at[x] < 0 ? 0 : at[x];
        const std::int32_t right = next[x] & 1, down = ((next[x] >> 1) & 1) * stride;
        const float a = src[i], b = src[i + right], c = src[i + down], d = src[i + down + right];
        const float top = a + fx[x] * (b - a), bottom = c + fx[x] * (d - c);
        const float v = top + fy[x] * (bottom - top);
        out[x] = at[x] < 0 ? fresh_value : v;
    }
}

[[gnu::always_inline]] inline void warp_amount_row(const float* src, const float* water, float* out,
                                                   const float* water_after, const std::int32_t* at, const float* fx,
                                                   const float* fy, const std::uint8_t* next, int width,
                                                   std::int32_t stride)
{
#pragma GCC ivdep
    for (int x = 0; x < width; ++x) {
        const std::int32_t i = at[x] < 0 ? 0 : at[x];
        const std::int32_t right = next[x] & 1, down = ((next[x] >> 1) & 1) * stride;
        const float a = src[i] * water[i], b = src[i + right] * water[i + right];
        const float c = src[i + down] * water[i + down], d = src[i + down + right] * water[i + down + right];
        const float top = a + fx[x] * (b - a), bottom = c + fx[x] * (d - c);
        const float amount = top + fy[x] * (bottom - top);
        out[x] = at[x] < 0 || !(water_after[x] > 0.f) ? 0.f : amount / water_after[x];
    }
}

/// The most planes a pass warps together (warp_group_row): a carry's groups.
constexpr int kGroup = 6;

/// Site x of a contiguous run (it reads its source at x + base, the one to its right
/// and the two below) for the N planes of a group: the fractions loaded once for all of
/// them, and for amounts (Amount) the water's four taps and its value after too; each
/// plane's value is warp_row's or warp_amount_row's, the same operations in the same
/// order.
template <int N, bool Amount>
[[gnu::always_inline]] inline void warp_group_site(const float* const src[kGroup], const float* water,
                                                   float* const out[kGroup], const float* water_after, const float* fx,
                                                   const float* fy, int x, std::int32_t stride)
{
    const float f = fx[x], g = fy[x];
    float wa = 1.f, wb = 1.f, wc = 1.f, wd = 1.f, after = 1.f;
    if constexpr (Amount) {
        wa = water[x], wb = water[x + 1], wc = water[x + stride], wd = water[x + stride + 1];
        after = water_after[x];
    }
    auto plane = [&](auto k) __attribute__((always_inline))
    {
        const float* p = src[k];
        if constexpr (Amount) {
            const float a = p[x] * wa, b = p[x + 1] * wb, c = p[x + stride] * wc, d = p[x + stride + 1] * wd;
            const float top = a + f * (b - a), bottom = c + f * (d - c);
            const float amount = top + g * (bottom - top);
            out[k][x] = !(after > 0.f) ? 0.f : amount / after;
        } else {
            const float a = p[x], b = p[x + 1], c = p[x + stride], d = p[x + stride + 1];
            const float top = a + f * (b - a), bottom = c + f * (d - c);
            out[k][x] = top + g * (bottom - top);
        }
    };
    unrolled<N>(plane);
}

template <int N, bool Amount>
[[gnu::always_inline]] inline void warp_group_run(const float* const src[kGroup], const float* water,
                                                  float* const out[kGroup], const float* water_after, const float* fx,
                                                  const float* fy, int x0, int x1, std::int32_t stride)
{
    for (int k = 0; k < N; ++k)
        prefetch_two_rows_below(src[k], x0, x1, stride);
    if constexpr (Amount)
        prefetch_two_rows_below(water, x0, x1, stride);
    const RunVectors v = run_vectors(x0, x1);
#pragma GCC ivdep
    for (int x = x0; x < v.end; ++x)
        warp_group_site<N, Amount>(src, water, out, water_after, fx, fy, x, stride);
#pragma GCC ivdep
    for (int x = v.tail; x < x1; ++x)
        warp_group_site<N, Amount>(src, water, out, water_after, fx, fy, x, stride);
}

/// warp_group_run for n planes (1 .. kGroup): the version compiled for K + 1 == n.
template <bool Amount, int... K>
[[gnu::always_inline]] inline void
warp_group_run_of(int n, std::integer_sequence<int, K...>, const float* const src[kGroup], const float* water,
                  float* const out[kGroup], const float* water_after, const float* fx, const float* fy, int x0, int x1,
                  std::int32_t stride)
{
    (void)((n == K + 1 &&
            (warp_group_run<K + 1, Amount>(src, water, out, water_after, fx, fy, x0, x1, stride), true)) ||
           ...);
}

/// Row y of `count` (1 .. kGroup) jobs that warp alike (same_group: planes, or amounts
/// by the same water): a job that skips the row (WarpJob::reads_nonzero) has it filled
/// with 0; the others' contiguous runs in one pass (warp_group_run: one function for
/// all of a row's runs, a call each had cost as much as a short run's vectors), their
/// other sites plane by plane (warp_row, warp_amount_row).
template <bool Amount>
[[gnu::always_inline]] inline void warp_group_row(const WarpJob* group, int count, const Sampler& s, int y)
{
    const WarpJob* jobs[kGroup] = {};
    float* out[kGroup] = {};
    int n = 0;
    for (int k = 0; k < count; ++k) {
        float* row = group[k].dst->row(y);
        if (group[k].reads_nonzero && !(*group[k].reads_nonzero)[size_t(y)]) {
            std::fill(row, row + s.width(), 0.f);
            continue;
        }
        jobs[n] = &group[k];
        out[n++] = row;
    }
    if (n == 0)
        return;
    const WarpJob& first = *jobs[0];
    const float *fx = s.fx.row(y), *fy = s.fy.row(y);
    const std::int32_t* at = s.at.row(y);
    const std::uint8_t* next = s.next.row(y);
    const auto stride = std::int32_t(first.src->stride());
    const float* water_after = Amount ? first.water_after->row(y) : nullptr;
    for (std::uint32_t r = s.row_runs[size_t(y)]; r < s.row_runs[size_t(y) + 1]; ++r) {
        const Sampler::Run& run = s.runs[r];
        const int x0 = run.x0, len = run.x1 - run.x0;
        if (!run.contiguous) {
            for (int k = 0; k < n; ++k)
                if constexpr (Amount)
                    warp_amount_row(jobs[k]->src->row(0), first.water->row(0), out[k] + x0, water_after + x0, at + x0,
                                    fx + x0, fy + x0, next + x0, len, stride);
                else
                    warp_row(jobs[k]->src->row(0), out[k] + x0, at + x0, fx + x0, fy + x0, next + x0, len, stride,
                             jobs[k]->fresh_value);
            continue;
        }
        const float* src[kGroup] = {};
        for (int k = 0; k < n; ++k)
            src[k] = jobs[k]->src->row(0) + run.base;
        const float* water = Amount ? first.water->row(0) + run.base : nullptr;
        warp_group_run_of<Amount>(n, std::make_integer_sequence<int, kGroup>(), src, water, out, water_after, fx, fy,
                                  x0, run.x1, stride);
    }
}

/// warp_group_row for either kind of job, in each of the kernel versions.
INKPLAY_VECTOR_CLONES
void warp_group_rows(const WarpJob* jobs, int n, const Sampler& s, int y0, int y1)
{
    for (int y = y0; y < y1; ++y)
        if (jobs[0].water)
            warp_group_row<true>(jobs, n, s, y);
        else
            warp_group_row<false>(jobs, n, s, y);
}

/// Rows a task warps, a group of planes at a time (each plane's rows one stretch of
/// memory).
constexpr int kWarpBand = 16;

} // namespace

void warp(const Plane& src, Plane& dst, const Sampler& s, float fresh_value)
{
    warp({WarpJob{&src, &dst, fresh_value}}, s);
}

std::vector<std::uint8_t> sources_wet(const Sampler& s, const std::vector<std::uint8_t>& wet)
{
    // (prefix counts of the wet rows: any in [first, last] in one subtraction)
    std::vector<int> before(wet.size() + 1, 0);
    for (size_t y = 0; y < wet.size(); ++y)
        before[y + 1] = before[y] + (wet[y] ? 1 : 0);
    std::vector<std::uint8_t> reads(size_t(s.height()), 0);
    for (size_t y = 0; y < reads.size(); ++y) {
        const auto [first, last] = s.source_rows[y];
        reads[y] = first <= last && before[size_t(last) + 1] - before[size_t(first)] > 0;
    }
    return reads;
}

namespace {

/// Whether one of n values is other than 0: their bits but the sign or'ed, a block of
/// them at a time (branch-free inside a block: it vectorises), stopping at the first
/// block that has one (a plane's nonzero rows stop early).
INKPLAY_VECTOR_CLONES
bool row_has_nonzero(const float* row, int n)
{
    constexpr int kBlock = 64;
    for (int x0 = 0; x0 < n; x0 += kBlock) {
        const int x1 = std::min(n, x0 + kBlock);
        std::uint32_t bits = 0;
#pragma GCC ivdep
        for (int x = x0; x < x1; ++x) {
            std::uint32_t b;
            std::memcpy(&b, row + x, sizeof b);
            bits |= b & 0x7fffffffu;
        }
        if (bits != 0)
            return true;
    }
    return false;
}

} // namespace

std::vector<std::uint8_t> nonzero_rows(const Plane& p)
{
    return nonzero_rows(std::vector<const Plane*>{&p});
}

std::vector<std::uint8_t> nonzero_rows(const std::vector<const Plane*>& planes)
{
    std::vector<std::uint8_t> rows(planes.empty() ? 0 : size_t(planes[0]->height()), 0);
    parallel_for_index(rows.size(), [&](size_t y) {
        rows[y] = std::any_of(planes.begin(), planes.end(),
                              [&](const Plane* p) { return row_has_nonzero(p->row(int(y)), p->width()); });
    });
    return rows;
}

namespace {

/// Whether two jobs warp alike (warp_group_row): both planes, or both amounts by the
/// same water.
bool same_group(const WarpJob& a, const WarpJob& b)
{
    return a.water == b.water && a.water_after == b.water_after && a.src->stride() == b.src->stride();
}

} // namespace

void warp(const std::vector<WarpJob>& jobs, const Sampler& s)
{
    for (const WarpJob& job : jobs)
        if (job.reads_nonzero && job.fresh_value != 0.f)
            throw Error(ErrorKind::internal, "a warp that skips its zero rows fills them with 0, not its fresh value");
    const int h = s.height();
    parallel_for_index(size_t((h + kWarpBand - 1) / kWarpBand), [&](size_t band) {
        const int y0 = int(band) * kWarpBand, y1 = std::min(h, y0 + kWarpBand);
        for (size_t j = 0; j < jobs.size();) {
            // Jobs that warp alike, one after another, warped together (the sampler's
            // fractions, and an amount's water, read once for them).
            size_t e = j + 1;
            while (e < jobs.size() && e - j < size_t(kGroup) && same_group(jobs[e], jobs[j]))
                ++e;
            warp_group_rows(&jobs[j], int(e - j), s, y0, y1);
            j = e;
        }
    });
}

} // namespace inkplay::sim

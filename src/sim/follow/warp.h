#pragma once
/// \file warp.h
/// The backward warp that carries a moving shot's planes (carry.h): each site reads
/// the plane bilinearly at the position a motion field gives it. Where it is computed
/// once for a frame's field (Sampler) every plane then costs four reads a site.
/// Bilinear in the form a + f (b - a): a zero offset, or four equal values, give the
/// value itself, bit for bit (a still shot changes nothing).

#include "sim/planes.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace inkplay::sim {

class Sampler {
  public:
    /// Site (x, y) reads at (x + dx, y + dy); where `fresh` is 1, or that position is
    /// more than half a site outside the canvas, it reads nothing (the fresh value).
    /// `fresh` may be empty (nothing fresh).
    Sampler(const Plane& dx, const Plane& dy, const MaskPlane& fresh);
    /// Makes it the sampler of the same motion with `fresh` (its sites read nothing):
    /// what constructing it with that mask gives, bit for bit, for the cost of the rows
    /// that have fresh sites (the disocclusion check samples by the motion before it
    /// knows what is fresh; the carry then uses the same sampler).
    void leave_fresh(const MaskPlane& fresh);

    int width() const { return m_width; }
    int height() const { return m_height; }
    /// Where site (x, y) reads: the offset of the top-left neighbour in a plane of this
    /// size (-1: nothing), the fractions to the right and down, and whether there is a
    /// neighbour to the right (bit 0) and below (bit 1), and whether the position was
    /// past the last sites, read from the edge (bit 2). Planes, so that a shot's frames
    /// reuse the memory (image::keep_freed_planes).
    image::PlaneT<std::int32_t> at;
    Plane fx, fy;
    MaskPlane next;
    static constexpr std::uint8_t kPastTheEdge = 4;
    /// Each row in runs: in a contiguous run site x reads from `base + x` with both
    /// neighbours there (a smooth motion's sites read their sources side by side), so a
    /// warp loads them as vectors instead of gathering them one by one.
    struct Run {
        int x0, x1;
        std::int32_t base;
        bool contiguous;
    };
    std::vector<Run> runs;
    std::vector<std::uint32_t> row_runs; ///< row y's runs are runs[row_runs[y] .. row_runs[y + 1])
    /// The source rows row y reads, or a few more: [first, last] (first > last: none).
    std::vector<std::pair<int, int>> source_rows;

    static constexpr size_t bytes_per_site = sizeof(std::int32_t) + 2 * sizeof(float) + sizeof(std::uint8_t);

  private:
    /// The runs and source rows of every row, or of the rows `redo` marks (the others
    /// keep theirs).
    void find_runs(const std::vector<std::uint8_t>* redo);
    int m_width = 0, m_height = 0;
    std::int32_t m_stride = 0; ///< the sampled planes' row stride, in values
};

/// Sites a run computes as one vector (AVX-512's width, two of AVX2's). A run's last
/// sites are the vector that ends at the run's end, overlapping the one before (those
/// sites computed twice, to the same values), not a tail one by one: a turning or
/// zooming camera's rows break into runs ~150 sites long (a carried paper's into
/// shorter ones), and their tails had cost more than their vectors.
constexpr int kRunVector = 16;

/// A run [x0, x1) in whole vectors: [x0, end), then the last vector [tail, x1) (tail =
/// end where there is no rest; a run shorter than a vector is all tail).
struct RunVectors {
    int end, tail;
};
[[gnu::always_inline]] inline RunVectors run_vectors(int x0, int x1)
{
    if (x1 - x0 < kRunVector)
        return {x0, x0};
    const int end = x0 + (x1 - x0) / kRunVector * kRunVector;
    return {end, end < x1 ? x1 - kRunVector : end};
}

/// Asks for the row two below `src`'s sites x0 .. x1, a cache line at a time: the
/// source row that a backward warp's next row reads and this one does not (a smooth
/// motion's next row reads one row further down). The hardware's prefetch does not
/// follow such reads from row to row: without this each plane's warp waited on memory
/// for a third of its time (docs/performance.md, "Moving shots"). Addresses as
/// integers: past a plane's last row it is a prefetch of nothing, not a pointer out of
/// bounds.
[[gnu::always_inline]] inline void prefetch_two_rows_below(const float* src, int x0, int x1, std::int32_t stride)
{
    constexpr int kLine = 64 / sizeof(float);
    const std::uintptr_t below = reinterpret_cast<std::uintptr_t>(src) + 2 * std::uintptr_t(stride) * sizeof(float);
    for (int x = x0; x < x1; x += kLine)
        __builtin_prefetch(reinterpret_cast<const void*>(below + std::uintptr_t(x) * sizeof(float)));
}

/// dst(x, y) = src at the sampler's position, or `fresh_value`.
void warp(const Plane& src, Plane& dst, const Sampler& s, float fresh_value);

/// One plane of a warp of several: dst = src at the sampler's position. With `water`
/// set, src is a concentration per unit of that water: what is warped is the amount
/// (src x water), then divided by `water_after` (the water warped; 0 where it is 0).
struct WarpJob {
    const Plane* src;
    Plane* dst;
    float fresh_value = 0.f;
    const Plane* water = nullptr;
    const Plane* water_after = nullptr;
    /// One flag a row of the result: some site of it reads a source row where `src` may
    /// be other than 0 (sources_wet of nonzero_rows(src), or of the rows that hold
    /// water for the water's planes); the other rows are 0, not warped: what the warp of
    /// their zeros gives, bit for bit. Null: every row is warped. Only with
    /// `fresh_value` 0 (a row read from nowhere is filled with 0 too).
    const std::vector<std::uint8_t>* reads_nonzero = nullptr;
};
/// Every job, in bands of rows: the sampler's rows are read once for all of them (they
/// stay in the cache), which is what makes carrying a state's ~40 planes affordable.
void warp(const std::vector<WarpJob>& jobs, const Sampler& s);

/// Which rows of the result of a warp by `s` read a source row for which `wet` is set.
std::vector<std::uint8_t> sources_wet(const Sampler& s, const std::vector<std::uint8_t>& wet);

/// Which rows of `p` hold a value other than 0 (-0 counts as 0, NaN does not).
std::vector<std::uint8_t> nonzero_rows(const Plane& p);
/// Which rows of any of `planes` (all of one size) do.
std::vector<std::uint8_t> nonzero_rows(const std::vector<const Plane*>& planes);

} // namespace inkplay::sim

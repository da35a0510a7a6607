#include "sim/follow/carry.h"

#include "common/error.h"
#include "sim/follow/carried_paper.h"
#include "sim/follow/lag.h"
#include "sim/follow/warp.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

namespace inkplay::sim {

namespace {

/// No site moves, nothing is fresh, the camera stands: carrying would change no value
/// (only the rounding of concentration -> amount -> concentration), so nothing is done.
bool is_still(const Carry& carry)
{
    const Affine identity;
    for (int i = 0; i < 6; ++i)
        if (carry.camera.m[i] != identity.m[i])
            return false;
    for (int y = 0; y < carry.dx.height(); ++y)
        for (int x = 0; x < carry.dx.width(); ++x)
            if (carry.dx.at(x, y) != 0.f || carry.dy.at(x, y) != 0.f || (!carry.fresh.empty() && carry.fresh.at(x, y)))
                return false;
    return true;
}

/// Runs `jobs` in groups as large as `scratch` (each job's dst is a scratch plane),
/// each group's results then swapped into the planes they came from.
void warp_in_place(std::vector<std::pair<Plane*, WarpJob>> jobs, const Sampler& s, std::vector<Plane>& scratch)
{
    for (size_t first = 0; first < jobs.size(); first += scratch.size()) {
        const size_t n = std::min(scratch.size(), jobs.size() - first);
        std::vector<WarpJob> group;
        for (size_t i = 0; i < n; ++i) {
            WarpJob job = jobs[first + i].second;
            job.dst = &scratch[i];
            group.push_back(job);
        }
        warp(group, s);
        for (size_t i = 0; i < n; ++i)
            std::swap(*jobs[first + i].first, scratch[i]);
    }
}

constexpr int kWarpGroup = 4; ///< planes warped in one pass (the scratch planes a carry needs)

/// The rows of `st` that hold water in any form: where none does, every plane of the
/// water (both layers, their constituents, the lattice, the velocity, the last step's
/// water and evaporation) is 0, and so is its warp. (Each row's scan stops at its
/// first wet block: a wet row costs little, a dry one saves the warp of ~25 planes.)
std::vector<std::uint8_t> wet_rows(const State& st)
{
    std::vector<const Plane*> water = {&st.rho, &st.s, &st.rho_prev, &st.evaporated};
    for (const Plane& f : st.f)
        water.push_back(&f);
    return nonzero_rows(water);
}

} // namespace

void carry_state(State& st, const Carry& carry, const CarryRules& rules)
{
    carry_state(st, Carry(carry), rules);
}

void carry_state(State& st, Carry&& carry, const CarryRules& rules)
{
    Carried& c = *st.carried;
    const bool recorded = move_by_whole_sites(c, carry, rules);
    const bool still = is_still(carry);
    std::optional<Sampler> own;
    const bool given = carry.sampler && carry.sampler->width() == st.width() && carry.sampler->height() == st.height();
    if (!still && !given)
        own.emplace(carry.dx, carry.dy, carry.fresh);
    if (!recorded) { // (else the motion as the vectors gave it is there already)
        c.moved_x = std::move(carry.dx);
        c.moved_y = std::move(carry.dy);
    }
    if (still)
        return;
    const Sampler& s = own ? *own : *carry.sampler;
    std::vector<Plane>& scratch = c.scratch;
    scratch.resize(kWarpGroup + 2);
    for (Plane& p : scratch)
        p.allocate(st.width(), st.height()); // (once: then the memory it has)
    Plane s_after = std::move(scratch[kWarpGroup]), rho_after = std::move(scratch[kWarpGroup + 1]);
    scratch.resize(kWarpGroup);
    // Rows of the result whose sources are dry: the water's planes are 0 there, not
    // warped (most of a shot is dry paper).
    const std::vector<std::uint8_t> reads_water = sources_wet(s, wet_rows(st));
    // The water of both layers first: their constituents are carried as amounts (per
    // unit of water before, divided by the water after), so pigment is conserved.
    const std::vector<std::uint8_t>* const wet = &reads_water;
    const WarpJob surface{&st.s, &s_after, 0.f, nullptr, nullptr, wet},
        lattice{&st.rho, &rho_after, 0.f, nullptr, nullptr, wet};
    warp({surface, lattice}, s);
    // (a group's amounts by the same water as far as they go: warp() reads that water
    // once for them)
    std::vector<std::pair<Plane*, WarpJob>> jobs;
    for (size_t first = 0; first < st.ps.size(); first += size_t(kWarpGroup)) {
        const size_t last = std::min(st.ps.size(), first + size_t(kWarpGroup));
        for (size_t c = first; c < last; ++c)
            jobs.push_back({&st.ps[c], {&st.ps[c], nullptr, 0.f, &st.s, &s_after, wet}});
        for (size_t c = first; c < last; ++c)
            jobs.push_back({&st.pf[c], {&st.pf[c], nullptr, 0.f, &st.rho, &rho_after, wet}});
    }
    warp_in_place(std::move(jobs), s, scratch);
    std::swap(st.s, s_after);
    std::swap(st.rho, rho_after);
    scratch.push_back(std::move(s_after));
    scratch.push_back(std::move(rho_after));
    // The lattice, the flow's own planes, the fixture, the coverage.
    jobs.clear();
    for (Plane& f : st.f)
        jobs.push_back({&f, {&f, nullptr, 0.f, nullptr, nullptr, wet}});
    for (Plane* p : {&st.ux, &st.uy, &st.rho_prev})
        jobs.push_back({p, {p, nullptr, 0.f, nullptr, nullptr, wet}});
    jobs.push_back({&st.rho_trim, {&st.rho_trim, nullptr, kNeverWet}});
    // The planes that are 0 where nothing was put or nothing happens (the ink fixed where
    // none was, the coverage off the objects, a palette's dried washes and their marks,
    // the evaporation away from drying water): rows that read only their zeros are 0,
    // not warped.
    std::vector<Plane*> sparse = {&st.evaporated, &st.h, &c.coverage};
    for (std::vector<Plane>* layer : {&st.px, &st.under})
        for (Plane& p : *layer)
            sparse.push_back(&p);
    // A palette's marks of dried washes go with them (a site that reads any part of a
    // dried one is marked: water coming back there folds its wash under).
    if (!st.under.empty())
        sparse.push_back(&st.dried);
    std::vector<std::vector<std::uint8_t>> reads_nonzero(sparse.size());
    for (size_t i = 0; i < sparse.size(); ++i) {
        reads_nonzero[i] = sources_wet(s, nonzero_rows(*sparse[i]));
        jobs.push_back({sparse[i], {sparse[i], nullptr, 0.f, nullptr, nullptr, &reads_nonzero[i]}});
    }
    warp_in_place(std::move(jobs), s, scratch); // (six at a time now: the water planes are free)
    carry_paper(st, carry, rules, s, scratch);
}

namespace {

/// The carried coverage a frame's deposit counts as already inked (follow_deposit): where
/// the last carry moved the site and brought it some coverage, the most of the 3 x 3
/// sites around; its own elsewhere (fresh paper, uncovered this frame, has none).
Plane coverage_held(const Carried& c)
{
    const Plane& cover = c.coverage;
    const int w = cover.width(), h = cover.height();
    Plane held(w, h, Plane::Uninitialized{});
    parallel_for_index(size_t(h), [&](size_t yi) {
        const int y = int(yi);
        const float *mx = c.moved_x.row(y), *my = c.moved_y.row(y);
        float* out = held.row(y);
        for (int x = 0; x < w; ++x) {
            float most = cover.row(y)[x];
            if (most > 0.f && (mx[x] != 0.f || my[x] != 0.f))
                for (int j = std::max(y - 1, 0); j <= std::min(y + 1, h - 1); ++j)
                    for (int i = std::max(x - 1, 0); i <= std::min(x + 1, w - 1); ++i)
                        most = std::max(most, cover.row(j)[i]);
            out[x] = most;
        }
    });
    return held;
}

} // namespace

void follow_deposit(State& st, Stamp& stamp, const Plane& alpha, float refresh_rate)
{
    Carried& carried = *st.carried;
    const Channels ch = st.channels;
    const int a_ch = ch.alpha();
    if (a_ch < 0)
        throw Error(ErrorKind::internal, "follow's refresh reads the alpha pigment, which this state does not carry");
    // Where the carry moved the ink, the coverage it carried is a bilinear sample of the
    // last frame's: along a moving silhouette it reads a little under the frame's alpha on
    // one side, a sliver that is not new paper, and inked as new every frame it would draw
    // a dark line round the object. New coverage there is what the frame covers past the
    // most the carried coverage holds within a site (its 3 x 3 neighbours); on fresh paper
    // (what came into view) and where nothing moved (a write-on), past the site's own.
    const Plane held = coverage_held(carried);
    parallel_for_index(size_t(st.height()), [&](size_t yi) {
        const int y = int(yi);
        const float* a = alpha.row(y);
        const float* had = held.row(y);
        float* cover = carried.coverage.row(y);
        float* water = stamp.water.row(y);
        for (int x = 0; x < st.width(); ++x) {
            const float fresh_share = std::max(a[x] - had[x], 0.f), covered = std::min(a[x], cover[x]);
            water[x] = a[x] > 0.f ? water[x] * (fresh_share / a[x]) : 0.f;
            const float w = refresh_rate * covered;
            const float frame_alpha = stamp.conc[a_ch].row(y)[x];
            if (w > 0.f && frame_alpha > 0.f) {
                float settled = 0.f;
                for (int k = 0; k < ch.pigments; ++k) {
                    const float colour = stamp.conc[k].row(y)[x] / frame_alpha; // the frame's C = 1 - R ...
                    float& ps = st.ps[k].row(y)[x];
                    float& pf = st.pf[k].row(y)[x];
                    float& px = st.px[k].row(y)[x];
                    ps += w * (colour * st.ps[a_ch].row(y)[x] - ps);
                    pf += w * (colour * st.pf[a_ch].row(y)[x] - pf);
                    const float before = px;
                    px += w * (colour * st.px[a_ch].row(y)[x] - px);
                    settled += px - before;
                }
                st.h.row(y)[x] = std::max(st.h.row(y)[x] + settled, 0.f); // h counts the settled pigment
            }
            cover[x] = a[x];
        }
    });
}

size_t carry_bytes_per_site()
{
    // The carried planes, then the carry's scratch: the sampler, the water after and
    // the planes of one group.
    return State::bytes_per_site({}, true) - State::bytes_per_site({}, false) + Sampler::bytes_per_site +
           (2 + kWarpGroup) * sizeof(float);
}

} // namespace inkplay::sim

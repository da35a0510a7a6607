#include "sim/simulation.h"

#include "common/error.h"
#include "sim/step/fast/kernels.h"
#include "sim/plane_sums.h"
#include "sim/site_params.h"
#include "sim/step/edge_band.h"
#include "sim/step/transport.h"

#include <cstdio>
#include <string>
#include <utility>

#include "sim/planes.h"

namespace inkplay::sim {

void Scratch::need_lattice(int width, int height)
{
    if (f[0].empty())
        for (auto& fi : f)
            fi.reset(width, height);
}

void Scratch::need_dry_share(int width, int height)
{
    if (dry_share.empty())
        dry_share.reset(width, height);
}

void Scratch::need_pigment(int width, int height, Channels channels)
{
    if (pf.empty())
        for (int c = 0; c < channels.count(); ++c)
            pf.emplace_back(width, height);
}

Simulation::Simulation(int width, int height, const InkParams& params, Channels channels)
    : Simulation(State(width, height, channels), params)
{
}

Simulation::Simulation(State state, const InkParams& params)
    : m_state(std::move(state)), m_params(params)
{
    if (params.palette && m_state.under.empty())  // a palette's washes glaze (pigment_exchange.h)
        m_state.layer_washes();
    set_tiling(kTileWidth, kTileHeight);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::set_reference_path(bool reference)
{
    m_reference = reference;
    if (reference)  // the plain pull streams into a second lattice
        m_scratch.need_lattice(m_state.width(), m_state.height());
}

void Simulation::set_tiling(int tile_width, int tile_height, bool skip_dry)
{
    const int w = m_state.width(), h = m_state.height();
    tile_width = std::max(1, tile_width);
    tile_height = std::max(1, tile_height);
    m_tiles_x = (w + tile_width - 1) / tile_width;
    m_tiles_y = (h + tile_height - 1) / tile_height;
    m_tiles.clear();
    m_all.clear();
    for (int ty = 0; ty < m_tiles_y; ++ty)
        for (int tx = 0; tx < m_tiles_x; ++tx) {
            m_all.push_back(int(m_tiles.size()));
            m_tiles.push_back({tx * tile_width, std::min(w, (tx + 1) * tile_width), ty * tile_height,
                               std::min(h, (ty + 1) * tile_height)});
        }
    m_books.assign(m_tiles.size(), {});
    m_skip_dry = skip_dry;
    m_rescan = true;
}

void Simulation::set_paper(PaperTextures paper)
{
    m_state.grain = std::move(paper.grain);
    m_state.alum = std::move(paper.alum);
    m_state.pinning = std::move(paper.pinning);
    m_state.relief = std::move(paper.relief);
}

template <typename Phase> void Simulation::for_tiles(const std::vector<int>& tiles, Phase&& phase)
{
    // Each phase writes only its own tile's sites from planes it does not write, so
    // neither the tiling nor the order of tiles changes a bit of the result.
    parallel_for_index(tiles.size(), [&](size_t i) { phase(m_tiles[tiles[i]], m_books[tiles[i]]); });
}

void Simulation::scan_for_water()
{
    const State& st = m_state;
    const bool lattice = !m_scratch.f[0].empty();
    m_water_now.assign(m_tiles.size(), 0);
    parallel_for_index(m_tiles.size(), [&](size_t t) {
        const Tile& tile = m_tiles[t];
        bool water = false;
        for (int y = tile.y0; y < tile.y1 && !water; ++y)
            for (int x = tile.x0; x < tile.x1 && !water; ++x) {
                // (rho_prev too: a tile whose water left in the last step still runs
                // once more, as it would have with the scheduler's memory; the fast
                // path's rho is rho_prev's plane after the step)
                water = st.s.at(x, y) != 0.f || st.rho.at(x, y) != 0.f || st.rho_prev.at(x, y) != 0.f
                        || st.deposited.at(x, y);
                for (int i = 0; i < d2q9::q; ++i)
                    water |= st.f[i].at(x, y) != 0.f || (lattice && m_scratch.f[i].at(x, y) != 0.f);
            }
        m_water_now[t] = water;
    });
    m_water_before = m_water_now;
    m_rescan = false;
}

void Simulation::plan_step()
{
    if (m_rescan)
        scan_for_water();
    if (!m_skip_dry)
        m_active = m_all;
    else
        find_active_tiles();
    m_rows.clear();  // m_active is in tile order: a new tile row starts a new entry
    for (int t : m_active) {
        if (m_rows.empty() || m_rows.back().ty != t / m_tiles_x) {
            fast::TileRow& row = m_rows.emplace_back();
            row.ty = t / m_tiles_x;
        }
        m_rows.back().tiles.push_back(m_tiles[t]);
        m_rows.back().index.push_back(t);
    }
    // The spans: a tile that continues the last one's run to its right widens it.
    m_spans.clear();
    int last = -2;
    for (int t : m_active) {
        const Tile& tile = m_tiles[t];
        if (t == last + 1 && t % m_tiles_x != 0)
            m_spans.back().x1 = tile.x1;
        else
            m_spans.push_back(tile);
        last = t;
    }
}

void Simulation::find_active_tiles()
{
    // A tile runs if it or a neighbouring tile holds water (now or a step ago): water
    // moves at most one site per step, and a dry tile's links to a wet one carry what
    // the wet one streams. On a periodic canvas the neighbours wrap around.
    m_active.clear();
    const bool wrap = m_state.periodic;
    auto had_water = [&](int nx, int ny) {
        if (wrap) {
            nx = (nx + m_tiles_x) % m_tiles_x;
            ny = (ny + m_tiles_y) % m_tiles_y;
        } else if (nx < 0 || ny < 0 || nx >= m_tiles_x || ny >= m_tiles_y) {
            return false;
        }
        const int n = ny * m_tiles_x + nx;
        return bool(m_water_now[n] || m_water_before[n]);
    };
    for (int ty = 0; ty < m_tiles_y; ++ty)
        for (int tx = 0; tx < m_tiles_x; ++tx) {
            bool near_water = false;
            for (int dy = -1; dy <= 1 && !near_water; ++dy)
                for (int dx = -1; dx <= 1 && !near_water; ++dx)
                    near_water = had_water(tx + dx, ty + dy);
            if (near_water)
                m_active.push_back(ty * m_tiles_x + tx);
        }
}

void Simulation::direct(SitePlanes planes)
{
    for (const SiteParam& s : site_params())
        if (const auto& p = s.plane(planes); p && (p->width() != m_state.width() || p->height() != m_state.height()))
            throw Error(ErrorKind::internal, "a directed parameter's plane differs in size from the simulation");
    sim::direct(m_params, std::move(planes));
}

void Simulation::deposit(const Stamp& stamp)
{
    if (stamp.width() != m_state.width() || stamp.height() != m_state.height())
        throw Error(ErrorKind::internal, "stamp size differs from the simulation");
    if (stamp.dry_brush_height > 0.f) {  // dry-brush: nothing lands in the paper's valleys
        Stamp touched = stamp;
        touched.dry_brush_height = 0.f;
        parallel_for_index(size_t(m_state.height()), [&](size_t yi) {
            const int y = int(yi);
            const float* height = m_state.relief.row(y);
            float* water = touched.water.row(y);
            for (int x = 0; x < m_state.width(); ++x)
                water[x] = height[x] >= stamp.dry_brush_height ? water[x] : 0.f;
        });
        deposit(touched);
        return;
    }
    if (m_rescan)
        scan_for_water();
    for (auto& b : m_books)
        b = {};
    for_tiles(m_all, [&](Tile tile, TileBooks& books) {
        if (m_reference)
            sim::deposit(m_state, m_params, stamp, tile, books);
        else
            fast::deposit(m_state, m_params, stamp, tile, books);
    });
    for (size_t t = 0; t < m_tiles.size(); ++t)
        m_water_now[t] |= m_books[t].water;
    m_pending_velocity = stamp.velocity;
}

void Simulation::step()
{
    State& st = m_state;
    const InkParams& p = m_params;
    plan_step();
    // (the paper's mean grain now: a carry or a fresh paper fading in changes it)
    if (p.fibre_fixture > 0.f && !st.grain.empty())
        st.grain_mean = float(mean_of(st.grain));
    for (int t : m_active) {
        m_books[t] = {};
        m_books[t].count_evaporation = m_count_evaporation;
    }
    const std::array<Plane, 2>* velocity = m_pending_velocity ? &*m_pending_velocity : nullptr;
    const bool impose = velocity || p.initial_velocity[0] != 0.f || p.initial_velocity[1] != 0.f;
    if (m_reference)
        for_tiles(m_active, [&](Tile tile, TileBooks& books) { seep(st, p, velocity, tile, books); });
    else
        for_tiles(m_active, [&](Tile tile, TileBooks& books) { fast::seep(st, p, velocity, impose, tile, books); });
    m_pending_velocity.reset();
    edge_band_phase();
    if (m_reference)
        reference_phases();
    else
        fused_phases();
    ++st.step;

    // The books, in tile order: deterministic sums whatever the threads did.
    m_evaporation = {};
    m_water_before = m_water_now;
    std::fill(m_water_now.begin(), m_water_now.end(), 0);
    for (int t : m_active) {  // m_active is in tile order
        m_evaporation.surface += m_books[t].surface;
        m_evaporation.boundary += m_books[t].boundary;
        m_water_now[t] = m_books[t].water;
    }
    m_last_active = int(m_active.size());
    m_evaporation_counted = m_count_evaporation;
}

const Evaporation& Simulation::last_evaporation() const
{
    if (!m_evaporation_counted)
        throw Error(ErrorKind::internal, "the last step did not count its evaporation (Simulation::count_evaporation)");
    return m_evaporation;
}

void Simulation::edge_band_phase()
{
    // The dry paper around each site, from the rho the flow phases start from (both
    // paths: seep left it in st.rho), for the boundary's evaporation (edge_band.h). A
    // tile with no dry site within the band's reach has a share of 0 everywhere, as
    // edge_band() would find: which tiles hold a dry site is read first (each active
    // tile's own rows, to its first dry site), so that the tiles of a wet area do not
    // each read the reach around them (three times their own rows).
    State& st = m_state;
    m_scratch.need_dry_share(st.width(), st.height());
    const EdgeBandKernel band = edge_band_kernel(m_params.edge_band);
    m_dry_in.assign(m_tiles.size(), 1);  // (a tile that does not run holds no water)
    parallel_for_index(m_active.size(), [&](size_t i) {
        const Tile& tile = m_tiles[size_t(m_active[i])];
        bool dry = false;
        for (int y = tile.y0; y < tile.y1 && !dry; ++y) {
            const float* rho = st.rho.row(y);
            for (int x = tile.x0; x < tile.x1; ++x)
                dry |= !(rho[x] > 0.f);
        }
        m_dry_in[size_t(m_active[i])] = dry;
    });
    // The tiles within the band's reach of a tile: every tile but the last of a row or
    // column is the first's size, so (radius / size + 1) whole tiles hold more than the
    // radius, and one more covers a short last tile on a periodic canvas.
    const Tile& first = m_tiles[0];
    const int reach_x = band.radius / (first.x1 - first.x0) + 2, reach_y = band.radius / (first.y1 - first.y0) + 2;
    auto dry_within_reach = [&](int t) {
        const int tx = t % m_tiles_x, ty = t / m_tiles_x;
        for (int j = -reach_y; j <= reach_y; ++j)
            for (int i = -reach_x; i <= reach_x; ++i) {
                int nx = tx + i, ny = ty + j;
                if (st.periodic) {
                    nx = (nx % m_tiles_x + m_tiles_x) % m_tiles_x;
                    ny = (ny % m_tiles_y + m_tiles_y) % m_tiles_y;
                } else if (nx < 0 || ny < 0 || nx >= m_tiles_x || ny >= m_tiles_y) {
                    continue;  // (outside a closed canvas is a wall, not dry paper)
                }
                if (m_dry_in[size_t(ny) * size_t(m_tiles_x) + size_t(nx)])
                    return true;
            }
        return false;
    };
    Plane& share = m_scratch.dry_share;
    parallel_for_index(m_active.size(), [&](size_t i) {
        const int t = m_active[i];
        const Tile& tile = m_tiles[size_t(t)];
        if (dry_within_reach(t))
            edge_band(st, st.rho, band, share, tile);
        else
            for (int y = tile.y0; y < tile.y1; ++y)
                std::fill(share.row(y) + tile.x0, share.row(y) + tile.x1, 0.f);
    });
}

void Simulation::reference_phases()
{
    State& st = m_state;
    const InkParams& p = m_params;
    for_tiles(m_active, [&](Tile tile, TileBooks&) { blocking(st, p, tile); });
    for_tiles(m_active, [&](Tile tile, TileBooks&) { collide(st, p, tile); });
    m_scratch.transport.need(st.width(), st.height());
    for_tiles(m_active, [&](Tile tile, TileBooks&) { stream(st, p, m_scratch, tile); });
    std::swap(st.f, m_scratch.f);
    for_tiles(m_active, [&](Tile tile, TileBooks& books) { macroscopic(st, p, m_scratch.dry_share, tile, books); });
    check_divergence();
    transport();
}

void Simulation::transport()
{
    // Two passes: every site's share first, which its neighbours' transport reads.
    State& st = m_state;
    m_scratch.need_pigment(st.width(), st.height(), st.channels);
    parallel_for_index(m_spans.size(),
                       [&](size_t i) { pigment_share(st, m_params, m_scratch.transport, m_spans[i]); });
    parallel_for_index(m_spans.size(), [&](size_t i) {
        transport_and_settle(st, m_params, m_scratch.transport, m_scratch.pf, m_spans[i]);
    });
    std::swap(st.pf, m_scratch.pf);
}

void Simulation::fused_phases()
{
    // The same phases, fast kernels, in fewer passes: blocking, collision, streaming
    // (in place, link by link) and the macroscopic update sweep a tile row at a time,
    // row by row (fast::stream_band), while the rows are in cache; then the transport,
    // the plain path's own (transport.h). Same bits.
    State& st = m_state;
    const InkParams& p = m_params;
    for_tiles(m_active, [&](Tile tile, TileBooks&) {
        // The rest of the tile is blocked and collides as it streams
        // (fast::stream_band); its last row now, before the tile row below streams
        // into it.
        const Tile now = st.periodic ? tile : fast::last_row(tile);
        fast::blocking(st, p, now);
        fast::collide(st, p, now);
    });
    stream_in_place();
    check_divergence();
    transport();
}

void Simulation::stream_in_place()
{
    State& st = m_state;
    const InkParams& p = m_params;
    const std::array<Plane*, d2q9::q> lattice = fast::streamed_lattice(st);
    m_scratch.transport.need(st.width(), st.height());
    LinkFlux& flux = m_scratch.transport.flux;
    if (st.periodic) {  // links wrap around into rows already updated: all links first
        for_tiles(m_active, [&](Tile tile, TileBooks&) { fast::stream_links(st, flux, tile); });
        for_tiles(m_active,
                  [&](Tile tile, TileBooks& books) {
                      fast::macroscopic(st, lattice, st.rho_prev, p, m_scratch.dry_share, tile, books);
                  });
    } else {
        parallel_for_index(m_rows.size(), [&](size_t r) {
            fast::stream_band(st, flux, p, lattice, st.rho_prev, m_scratch.dry_share, m_rows[r], m_books.data());
        });
        // The last rows, once the tile row below has streamed.
        for_tiles(m_active, [&](Tile tile, TileBooks& books) {
            fast::macroscopic(st, lattice, st.rho_prev, p, m_scratch.dry_share, fast::last_row(tile), books);
        });
    }
    fast::rename_streamed_planes(st);
    // The new rho went to rho_prev's plane; the old one, which the flow phases started
    // from, becomes rho_prev (fast::seep does not copy it). A tile that did not run
    // is dry in both (Simulation.h: it held no water for two steps).
    std::swap(st.rho, st.rho_prev);
}

void Simulation::check_divergence() const
{
    const Divergence* first = nullptr;  // the first bad site in row-major order
    for (int t : m_active) {
        const Divergence& d = m_books[t].divergence;
        if (d.found && (!first || d.y < first->y || (d.y == first->y && d.x < first->x)))
            first = &d;
    }
    if (!first)
        return;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "the simulation diverged at step %lld, site (%d, %d): rho = %g, lattice |u| = %g "
                  "(limits: rho >= %g, |u| <= %g). Likely cause: omega = %g too close to 2, or "
                  "initialVelocity / speedScale too large",
                  m_state.step + 1, first->x, first->y, first->rho, first->speed, kNegativeDensityTolerance,
                  kDivergedLatticeSpeed, m_params.omega);
    throw Error(ErrorKind::numerical, buf);
}

double Simulation::total_water() const
{
    double total = 0;
    for (int y = 0; y < m_state.height(); ++y) {
        double row = 0;
        for (int x = 0; x < m_state.width(); ++x)
            row += double(m_state.s.at(x, y)) + double(m_state.rho.at(x, y));
        total += row;
    }
    return total;
}

size_t Simulation::bytes_per_site(const InkParams& params, Channels channels)
{
    // (with a palette, the glazing's layer under per pigment and the dried marks: layer_washes)
    const size_t layers = params.palette ? size_t(channels.pigments + 1) * sizeof(float) : 0;
    return bytes_per_site(channels) + layers;
}

size_t Simulation::bytes_per_site(Channels channels)
{
    // Streaming is in place; the transport writes a second pf and reads the links'
    // water and the pigment shares (transport.h).
    const size_t pigment = channels.count() * sizeof(float);
    const size_t transport = (std::tuple_size_v<LinkFlux> + 1) * sizeof(float);
    const size_t dry_share = sizeof(float);  // (edge_band.h)
    return State::bytes_per_site(channels) + pigment + transport + dry_share;
}

}  // namespace inkplay::sim

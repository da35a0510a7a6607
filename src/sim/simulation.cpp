#include "sim/simulation.h"

#include "common/error.h"
#include "sim/fast/kernels.h"

#include <cstdio>
#include <string>
#include <utility>

#include "sim/parallel.h"

namespace inkplay::sim {

void Scratch::reset(int width, int height, Channels channels)
{
    for (auto& fi : f)
        fi.reset(width, height);
    pf.clear();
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
    m_scratch.reset(m_state.width(), m_state.height(), m_state.channels);
    set_tiling(kTileWidth, kTileHeight);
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

void Simulation::set_paper(Plane grain, Plane alum, Plane pinning)
{
    m_state.grain = std::move(grain);
    m_state.alum = std::move(alum);
    m_state.pinning = std::move(pinning);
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
    m_water_now.assign(m_tiles.size(), 0);
    parallel_for_index(m_tiles.size(), [&](size_t t) {
        const Tile& tile = m_tiles[t];
        bool water = false;
        for (int y = tile.y0; y < tile.y1 && !water; ++y)
            for (int x = tile.x0; x < tile.x1 && !water; ++x) {
                water = st.s.at(x, y) != 0.f || st.rho.at(x, y) != 0.f || st.deposited.at(x, y);
                for (int i = 0; i < d2q9::q; ++i)
                    water |= st.f[i].at(x, y) != 0.f || m_scratch.f[i].at(x, y) != 0.f;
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
    if (!m_skip_dry) {
        m_active = m_all;
        return;
    }
    m_active.clear();
    for (int ty = 0; ty < m_tiles_y; ++ty)
        for (int tx = 0; tx < m_tiles_x; ++tx) {
            bool near_water = false;
            for (int ny = std::max(0, ty - 1); ny <= std::min(m_tiles_y - 1, ty + 1) && !near_water; ++ny)
                for (int nx = std::max(0, tx - 1); nx <= std::min(m_tiles_x - 1, tx + 1); ++nx) {
                    const int n = ny * m_tiles_x + nx;
                    near_water |= m_water_now[n] || m_water_before[n];
                }
            if (near_water)
                m_active.push_back(ty * m_tiles_x + tx);
        }
}

void Simulation::deposit(const Stamp& stamp)
{
    if (stamp.width() != m_state.width() || stamp.height() != m_state.height())
        throw Error(ErrorKind::internal, "stamp size differs from the simulation");
    if (m_rescan)
        scan_for_water();
    for (auto& b : m_books)
        b = {};
    for_tiles(m_all, [&](Tile tile, TileBooks& books) { sim::deposit(m_state, m_params, stamp, tile, books); });
    for (size_t t = 0; t < m_tiles.size(); ++t)
        m_water_now[t] |= m_books[t].water;
    m_pending_velocity = stamp.velocity;
    m_fresh_deposit = true;
}

void Simulation::step()
{
    State& st = m_state;
    const InkParams& p = m_params;
    plan_step();
    for (int t : m_active)
        m_books[t] = {};
    const std::array<Plane, 2>* velocity = m_pending_velocity ? &*m_pending_velocity : nullptr;
    const bool impose = velocity || p.initial_velocity[0] != 0.f || p.initial_velocity[1] != 0.f;
    if (m_reference || (impose && m_fresh_deposit))  // only the plain seep imposes a frame's velocity
        for_tiles(m_active, [&](Tile tile, TileBooks& books) { seep(st, p, velocity, tile, books); });
    else
        for_tiles(m_active, [&](Tile tile, TileBooks& books) { fast::seep(st, p, tile, books); });
    m_pending_velocity.reset();
    m_fresh_deposit = false;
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
}

void Simulation::reference_phases()
{
    State& st = m_state;
    const InkParams& p = m_params;
    for_tiles(m_active, [&](Tile tile, TileBooks&) { blocking(st, p, tile); });
    for_tiles(m_active, [&](Tile tile, TileBooks&) { collide(st, p, tile); });
    for_tiles(m_active, [&](Tile tile, TileBooks& books) { stream(st, p, m_scratch, tile, books); });
    std::swap(st.f, m_scratch.f);
    for_tiles(m_active, [&](Tile tile, TileBooks& books) { macroscopic(st, p, tile, books); });
    check_divergence();
    for_tiles(m_active, [&](Tile tile, TileBooks&) { advect(st, p, m_scratch, tile); });
    std::swap(st.pf, m_scratch.pf);
    for_tiles(m_active, [&](Tile tile, TileBooks&) { fixture(st, p, tile); });
}

void Simulation::fused_phases()
{
    // The same phases, fast kernels, three passes instead of six: a pass runs one
    // phase after another on a tile while its planes are in cache. That is safe where
    // no phase of the pair reads, on a neighbouring tile, a plane the other writes:
    // collide writes only its own f, which blocking never reads; macroscopic only
    // its own streamed f, rho and u, which streaming never reads; fixture only its own
    // advected pf, px, h and rho_trim, which advection never reads. Same bits.
    State& st = m_state;
    const InkParams& p = m_params;
    for_tiles(m_active, [&](Tile tile, TileBooks&) {
        fast::blocking(st, p, tile);
        fast::collide(st, p, tile);
    });
    for_tiles(m_active, [&](Tile tile, TileBooks& books) {
        stream(st, p, m_scratch, tile, books);
        fast::macroscopic(st, m_scratch.f, p, tile, books);
    });
    std::swap(st.f, m_scratch.f);
    check_divergence();
    for_tiles(m_active, [&](Tile tile, TileBooks&) {
        fast::advect(st, p, m_scratch, tile);
        fast::fixture(st, m_scratch.pf, p, tile);
    });
    std::swap(st.pf, m_scratch.pf);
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

size_t Simulation::bytes_per_site(Channels channels)
{
    const size_t scratch = (d2q9::q + channels.count()) * sizeof(float);
    return State::bytes_per_site(channels) + scratch;
}

}  // namespace inkplay::sim

#include "sim/simulation.h"

#include "common/error.h"

#include <cstdio>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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
    m_ledger.reset(m_state.height());
    m_divergence.resize(m_state.height());
}

void Simulation::set_paper(Plane grain, Plane alum, Plane pinning)
{
    m_state.grain = std::move(grain);
    m_state.alum = std::move(alum);
    m_state.pinning = std::move(pinning);
}

template <typename Phase> void Simulation::for_rows(Phase&& phase)
{
    // Each phase writes only its own rows' sites from planes it does not write, so
    // the split does not change a bit of the result.
    tbb::parallel_for(tbb::blocked_range<int>(0, m_state.height(), 4),
                      [&](const tbb::blocked_range<int>& r) { phase(Rows{r.begin(), r.end()}); });
}

void Simulation::deposit(const Stamp& stamp)
{
    if (stamp.width() != m_state.width() || stamp.height() != m_state.height())
        throw Error(ErrorKind::internal, "stamp size differs from the simulation");
    for_rows([&](Rows rows) { sim::deposit(m_state, m_params, stamp, rows); });
    m_pending_velocity = stamp.velocity;
}

void Simulation::step()
{
    State& st = m_state;
    const InkParams& p = m_params;
    const std::array<Plane, 2>* velocity = m_pending_velocity ? &*m_pending_velocity : nullptr;
    for_rows([&](Rows rows) { seep(st, p, velocity, rows); });
    m_pending_velocity.reset();
    for_rows([&](Rows rows) { blocking(st, p, rows); });
    for_rows([&](Rows rows) { collide(st, p, rows); });
    for_rows([&](Rows rows) { stream(st, p, m_scratch, m_ledger, rows); });
    std::swap(st.f, m_scratch.f);
    for_rows([&](Rows rows) { macroscopic(st, p, m_ledger, m_divergence, rows); });
    check_divergence();
    for_rows([&](Rows rows) { advect(st, p, m_scratch, rows); });
    std::swap(st.pf, m_scratch.pf);
    for_rows([&](Rows rows) { fixture(st, p, rows); });
    ++st.step;

    m_evaporation = {};
    for (int y = 0; y < st.height(); ++y) {  // fixed order: deterministic sums
        m_evaporation.surface += m_ledger.surface[y];
        m_evaporation.boundary += m_ledger.boundary[y];
    }
}

void Simulation::check_divergence() const
{
    for (const Divergence& d : m_divergence) {
        if (!d.found)
            continue;
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "the simulation diverged at step %lld, site (%d, %d): rho = %g, lattice |u| = %g "
                      "(limits: rho >= %g, |u| <= %g). Likely cause: omega = %g too close to 2, or "
                      "initialVelocity / speedScale too large",
                      m_state.step + 1, d.x, d.y, d.rho, d.speed, kNegativeDensityTolerance,
                      kDivergedLatticeSpeed, m_params.omega);
        throw Error(ErrorKind::numerical, buf);
    }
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

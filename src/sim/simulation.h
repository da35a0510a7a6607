#pragma once
/// \file simulation.h
/// The ink model's front door: a State, the parameters, and step().

#include "sim/params.h"
#include "sim/phases.h"
#include "sim/stamp.h"
#include "sim/state.h"

#include <optional>

namespace inkplay::sim {

/// Water removed by evaporation in the last step, for the books of the tests.
struct Evaporation {
    double surface = 0;   ///< epsilon_s
    double boundary = 0;  ///< epsilon_b
};

class Simulation {
public:
    Simulation(int width, int height, const InkParams& params, Channels channels = {});
    /// Takes over a complete state (a resumed checkpoint, or one a test built).
    Simulation(State state, const InkParams& params);

    /// Paper textures, each width x height in [0, 1].
    void set_paper(Plane grain, Plane alum, Plane pinning);

    /// Phase 1: puts a frame on the surface layer; it seeps in on the next step().
    void deposit(const Stamp& stamp);
    /// Phases 2-8 of model.md. Throws Error(numerical) naming the step and site when
    /// the numbers leave the model's domain.
    void step();

    const State& state() const { return m_state; }
    State& state() { return m_state; }
    const InkParams& params() const { return m_params; }
    const Evaporation& last_evaporation() const { return m_evaporation; }

    /// Total water sum(s + rho), summed in a fixed order.
    double total_water() const;

    /// Bytes per site of the whole allocation (state + scratch), for the RAM estimate.
    static size_t bytes_per_site(Channels channels = {});

private:
    template <typename Phase> void for_rows(Phase&& phase);
    void check_divergence() const;

    State m_state;
    InkParams m_params;
    Scratch m_scratch;
    WaterLedger m_ledger;
    std::vector<Divergence> m_divergence;
    std::optional<std::array<Plane, 2>> m_pending_velocity;
    Evaporation m_evaporation;
};

}  // namespace inkplay::sim

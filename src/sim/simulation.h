#pragma once
/// \file simulation.h
/// The ink model's front door: a State, the parameters, and step().
///
/// The tile scheduler: the canvas is cut into tiles; each phase runs over the tiles
/// in parallel (TBB), and a tile is left out of a step when neither it nor any of its
/// eight neighbours held water at the end of the last two steps: then every phase
/// would leave it exactly as it is (both double buffers hold zeros there), so the
/// cost of a step follows the wet area. Results do not depend on the tiling, on
/// skipping, or on the threads (tested).

#include "sim/paper/paper.h"
#include "sim/params.h"
#include "sim/step/phases.h"
#include "sim/stamp.h"
#include "sim/state.h"

#include <optional>

namespace inkplay::sim {

namespace fast {
struct TileRow;  // the fast kernels' own (fast/kernels.h): private to the model
}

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
    ~Simulation();
    Simulation(Simulation&&) noexcept;
    Simulation& operator=(Simulation&&) noexcept;

    /// The paper's textures, each width x height in [0, 1].
    void set_paper(PaperTextures paper);

    /// Phase 1: puts a frame on the surface layer; it seeps in on the next step().
    void deposit(const Stamp& stamp);
    /// Art direction: the parameters a shot gives per site, for the steps from now on
    /// (until the next call; an empty SitePlanes: the shot's values everywhere). Each
    /// plane is the canvas' size, or Error(internal).
    void direct(SitePlanes planes);
    /// Phases 2-8 of docs/model.md. Throws Error(numerical) naming the step and site when
    /// the numbers leave the model's domain.
    void step();

    const State& state() const { return m_state; }
    /// Mutable access (tests, resumed runs): the next step rescans every tile for water,
    /// so it has a name of its own and is never taken by accident.
    State& mutable_state()
    {
        m_rescan = true;
        return m_state;
    }

    /// Tiles of tile_width x tile_height sites (the last row and column of tiles may be
    /// smaller); with skip_dry false every tile runs every step (the reference path).
    void set_tiling(int tile_width, int tile_height, bool skip_dry = true);
    /// Runs the plain phases of phases.h instead of the fast kernels of
    /// fast/kernels.h: the reference the tests compare the fast path with.
    void set_reference_path(bool reference);
    int tile_count() const { return int(m_tiles.size()); }
    /// Tiles the last step ran.
    int active_tiles() const { return m_last_active; }
    const InkParams& params() const { return m_params; }
    /// Counts the water each step's evaporation removes, for last_evaporation() (off by
    /// default: only the tests' books read it, and the count costs a step ~5 %).
    void count_evaporation(bool on) { m_count_evaporation = on; }
    /// The last step's evaporation; throws unless count_evaporation(true) came before it.
    const Evaporation& last_evaporation() const;

    /// Total water sum(s + rho), summed in a fixed order.
    double total_water() const;

    /// Bytes per site of the whole allocation (state + scratch), for the RAM estimate.
    static size_t bytes_per_site(Channels channels = {});
    /// The same for a run of `params` on a closed canvas (a palette's glazing layers too).
    static size_t bytes_per_site(const InkParams& params, Channels channels = {});

    /// Default tile size: at least ~8 tiles per thread at HD; 128 sites (512 bytes)
    /// per row so that each plane's rows are runs the hardware prefetcher follows
    /// (measured: 1920x1080 fully wet ~1.2x faster than 64x16, a 10 % stroke still
    /// ~6x faster than the fully wet frame).
    static constexpr int kTileWidth = 128, kTileHeight = 8;

private:
    template <typename Phase> void for_tiles(const std::vector<int>& tiles, Phase&& phase);
    void plan_step();
    void stream_in_place();  ///< the fast path's streaming and macroscopic update
    void find_active_tiles();  ///< m_active: the tiles with water in or next to them
    void scan_for_water();
    void check_divergence() const;
    void reference_phases();  ///< blocking .. fixture, the plain phases, one pass each
    void fused_phases();      ///< the same with the fast kernels, the lattice's fused in one sweep
    void transport();         ///< pigment transport and fixture (transport.h), both paths
    void edge_band_phase();   ///< the dry paper around each site (edge_band.h), both paths

    State m_state;
    bool m_reference = false;
    InkParams m_params;
    Scratch m_scratch;
    std::optional<std::array<Plane, 2>> m_pending_velocity;
    Evaporation m_evaporation;
    bool m_count_evaporation = false;
    bool m_evaporation_counted = false; ///< the last step counted it

    std::vector<Tile> m_tiles;
    int m_tiles_x = 0, m_tiles_y = 0;
    bool m_skip_dry = true;
    bool m_rescan = true;
    std::vector<TileBooks> m_books;
    std::vector<std::uint8_t> m_water_now, m_water_before;  ///< per tile, end of the last two steps
    std::vector<int> m_active, m_all;
    std::vector<fast::TileRow> m_rows;        ///< m_active cut into tile rows (stream_band)
    std::vector<std::uint8_t> m_dry_in;       ///< per tile: it holds a dry site (edge_band_phase)
    std::vector<Tile> m_spans;  ///< m_active's runs of adjacent tiles in a tile row, each one Tile (plan_step)
    int m_last_active = 0;
};

}  // namespace inkplay::sim

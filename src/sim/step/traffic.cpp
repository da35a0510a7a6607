#include "sim/step/traffic.h"

#include "sim/step/lattice.h"
#include "sim/simulation.h"

namespace inkplay::sim {

std::vector<PhaseTraffic> step_traffic(Channels ch, bool fused, int tile_height)
{
    const double f = sizeof(float), q = d2q9::q, nc = ch.count(), mask = 1;
    // {phase, read, written in place, written to a fresh buffer}
    auto phase = [](std::string name, double read, double in_place, double fresh) {
        return PhaseTraffic{std::move(name), read, in_place + fresh, fresh};
    };
    const double rest = 1 - 1.0 / tile_height;  // rows a tile row's sweep blocks and collides
    if (fused)
        return {
            // s, rho, deposited mask; the mask in place (s, rho, f, pf only where water
            // seeps; rho_prev is the plane the last step's rho left: no copy)
            phase("seep", 2 * f + mask, mask, 0),
            // the dry paper around each site: rho (+ the band's rows, in cache); fresh
            phase("edge band", f, 0, f),
            // the tiles' last rows: blocking's rho, G, A, P, h, glue, collision's f (in
            // place); kappa, pinned fresh
            phase("blocking+collide (tiles' last rows)", (6 * f + q * f) / tile_height, q * f / tile_height,
                  (f + mask) / tile_height),
            // the other rows blocked (rho, G, A, P, h, glue; kappa, pinned fresh) and
            // collided, every row streamed (f, and the last rows' kappa) and updated,
            // row by row (the relief and the dry share for evaporation): f in place;
            // rho (into rho_prev's plane), ux, uy, evaporated fresh (and the links'
            // water, four planes fresh: link_flux.h)
            phase("blocking+collide+stream+macroscopic", rest * 6 * f + q * f + f / tile_height + 2 * f, q * f,
                  8 * f + rest * (f + mask)),
            // the tiles' last rows once more: f in place, rho, ux, uy fresh
            phase("macroscopic (tiles' last rows)", q * f / tile_height, q * f / tile_height, 3 * f / tile_height),
            // the pigment shares: the links' water, rho_prev, ux, uy; the share fresh
            phase("pigment share", 4 * f + 3 * f, 0, f),
            // the transport: the links' water, the shares, rho, rho_prev, evaporated, pf
            // (+ neighbour rows); the fixture's px, h, rho_trim in place; pf fresh
            phase("transport+fixture", 5 * f + 3 * f + nc * f + nc * f + 2 * f, nc * f + 2 * f, nc * f),
        };
    return {
        // s, rho, deposited mask; rho in place, rho_prev fresh (s, f, pf only where water seeps)
        phase("seep", 2 * f + mask, f, f),
        phase("edge band", f, 0, f),
        // rho (+ neighbour rows), G, A, P, h, glue; kappa and pinned fresh
        phase("blocking", 6 * f, 0, f + mask),
        // rho, f; f in place
        phase("collide", f + q * f, q * f, 0),
        // kappa, f (+ neighbour rows); the other lattice and the links' water fresh
        phase("stream", f + q * f, 0, q * f + 4 * f),
        // f, the dry share, relief; f in place (evaporation); rho, ux, uy, evaporated fresh
        phase("macroscopic", q * f + 2 * f, q * f, 4 * f),
        phase("pigment share", 4 * f + 3 * f, 0, f),
        phase("transport+fixture", 5 * f + 3 * f + nc * f + nc * f + 2 * f, nc * f + 2 * f, nc * f),
    };
}

double bytes_per_site_step(Channels ch, bool fused, int tile_height)
{
    double total = 0;
    for (const auto& p : step_traffic(ch, fused, tile_height > 0 ? tile_height : Simulation::kTileHeight))
        total += p.total();
    return total;
}

}  // namespace inkplay::sim

#pragma once
// The speed anchor: an LBM of this model's own, written apart from src/sim/, that
// shows what the machine gives for the model's lattice part, one fused sweep per band
// of rows. The `lbm` case is measured against it (docs/performance.md).
//
// What it does per step and site (the model's, docs/model.md, phases 3-6): collision
// (BGK with the ψ fade of the advection, ω faded towards 1 as ψ falls, the lattice speed
// clamped; dry sites untouched); streaming by pull with partial bounce-back (the link's
// κ the mean of its two sites', clamped to [0, 1]; the canvas edge a wall); the
// macroscopic update (ρ, u, evaporation ε_s on the relief plus ε_b by the sides facing
// dry paper, never below zero, the speed clamp, the speed scale). Not the books (the
// water's totals) nor the divergence guard: bookkeeping, not the lattice.
//
// Two versions: `plain_step`, one scalar pass per phase (as sim/'s plain phases are
// written), and `fused_step`, each band collides a row ahead into a three-row ring that
// stays in L2, then streams and updates the row behind in one loop with the nine values
// in registers. The same bits (checked by `anchor_self_check`).

#include "image/plane.h"

#include <array>
#include <string>

namespace inkplay::bench {

struct AnchorParams {
    float rho0 = 1.f, alpha = 0.2f, omega = 1.f, speed_limit = 0.15f;
    float epsilon_s = 0.f, epsilon_b = 0.f, epsilon_relief = 0.f, speed_scale = 1.f;
};

/// A lattice and its fields; `kappa` and `relief` are the paper's (read only). The nine
/// populations of lattice row y are rows 9 y .. 9 y + 8 of `f`: one base pointer a row
/// reaches all nine at offsets known when the row stride is.
struct AnchorState {
    image::Plane f;
    image::Plane rho, ux, uy, kappa, relief;
    int width() const { return rho.width(); }
    int height() const { return rho.height(); }
    float& population(int i, int x, int y) { return f.row(9 * y + i)[x]; }
    float population(int i, int x, int y) const { return f.row(9 * y + i)[x]; }
};

/// One step from `in` to `out` (f, rho, ux, uy written; kappa and relief read from `in`).
void plain_step(const AnchorState& in, AnchorState& out, const AnchorParams& p);
/// The same step, fused, in bands of `band` rows over the threads TBB gives (compiled for
/// a row stride of 3840 too: the bench's 4K canvas).
void fused_step(const AnchorState& in, AnchorState& out, const AnchorParams& p, int band);

/// Runs both versions `steps` steps from `start` at several band heights and compares
/// every plane bit for bit; empty when they agree, else what differed first.
std::string anchor_self_check(const AnchorState& start, const AnchorParams& p, int steps);

} // namespace inkplay::bench

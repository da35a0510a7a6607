#pragma once
// Issue #12's measures: the lattice part of the step (the `lbm` case) and the full step
// against the anchor (anchor_lbm.h), each timed in turns with it.

#include "cases.h"

#include <string>
#include <vector>

namespace inkplay::bench {

/// The `lbm` case and the anchor at w x h, in turns: the lbm case's rate as a share of
/// the anchor's, the median of the rounds' ratios with its quartiles.
std::vector<Result> lbm_cases(int w, int h, int threads, bool quick);

/// The note for the full HD step: its rate as a share of the anchor's at 4K, in turns.
std::string full_against_anchor(bool quick);

}  // namespace inkplay::bench

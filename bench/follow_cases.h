#pragma once
// The `follow` case: a moving shot's transport between frames (docs/performance.md).

#include "cases.h"

#include <vector>

namespace inkplay::bench {

/// The vectors to carry, the state and paper carried (fully wet, a tenth wet, a pan) and
/// the floors a carry is measured against, at w x h.
std::vector<Result> follow_cases(int w, int h, int threads, bool quick);

}  // namespace inkplay::bench

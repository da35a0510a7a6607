#pragma once
/// \file plane_sums.h
/// Sums over whole planes in a fixed order: the same bits for any thread count.

#include "sim/planes.h"

namespace inkplay::sim {

/// The mean of a plane, summed by rows (each in row_sum's order), rows in order.
double mean_of(const Plane& t);

}  // namespace inkplay::sim

#pragma once
/// \file subsite_shift.h
/// A plane sampled at every pixel moved by one fraction of a pixel, (x + dx, y + dy):
/// the moving shots' lag (sim/follow/lag.h) samples the frame a shot deposits and the
/// frame it writes this way, once a frame each.
///
/// Separable Catmull-Rom (cubic convolution with a = -1/2, Keys 1981), each pass
/// limited to the two taps it falls between, so that it makes no ring, no value below
/// the least or above the greatest of its neighbours (no negative ink), and keeps more
/// of the fine detail than bilinear. (At a shift of exactly half a pixel every
/// interpolating kernel loses the Nyquist frequency.) A whole shift copies; past an edge
/// the edge's value.

#include "image/plane.h"

#include <vector>

namespace inkplay::image {

/// The plane's samples at (x + dx, y + dy).
Plane shifted_by_fraction(const Plane& plane, double dx, double dy);
/// Each plane replaced by its samples at (x + dx, y + dy).
void shift_by_fraction(const std::vector<Plane*>& planes, double dx, double dy);

}  // namespace inkplay::image

#pragma once
/// \file vectors.h
/// Motion vectors as the model uses them (docs/model.md "Moving shots"): decoded from a
/// renderer's convention into sites with y down, turned into what carries one frame's
/// paper onto the next (the backward field, the sites coming into view, the camera's
/// part of the motion), and into a velocity.

#include "motion/convention.h"
#include "sim/follow/carry.h"

#include <optional>
#include <vector>

namespace inkplay::motion {

/// `read` holds the channels of `channels` in order (x, y, then the reverse's x, y when
/// there are any); `alpha` the frame's alpha where the vectors are premultiplied.
sim::FrameVectors decode(std::vector<sim::Plane> read, const Channels& channels, const Convention& c,
                         const sim::Plane* alpha);

/// Gives the empty sites around content (alpha below a half) within `margin` sites of it
/// the vectors of the nearest content: the ink that bleeds out of a moving thing onto
/// empty paper moves with it instead of staying behind as a ring each frame. Beyond the
/// margin the vectors are left as they are (a renderer writes zero where nothing is).
void extend_into_empty(sim::FrameVectors& v, const sim::Plane& alpha, float margin);

/// Where the content goes from each site in a frame, in sites per frame.
sim::Field velocity_of(const sim::FrameVectors& v);

/// The backward field of the next frame from a forward one (where a site's content came
/// from), by fixed-point iteration: b(p) = -f(p + b(p)).
sim::Field invert(const sim::Field& forward);

/// What carries frame n-1's paper onto frame n, from both frames' vectors. A site comes
/// into view (fresh) where the two frames disagree about it by more than `tolerance`
/// sites plus a quarter of its motion: the forward vectors of n-1 at the site's source
/// should lead back to it, or, with only backward vectors, the source's own should
/// match. Without frame n-1's vectors (null: it has no input) only frame n's backward
/// vectors can carry, and only what comes from outside the frame is fresh; with
/// neither, nothing carries (nullopt).
std::optional<sim::Carry> carry_between(const sim::FrameVectors* previous, const sim::FrameVectors& current,
                                        float tolerance);

/// The camera's part of a backward field: the similarity (scale, rotation, shift) that
/// fits the sites not in `fresh` best in least squares, refitted without the sites it
/// leaves more than a site plus a tenth of their motion off (what moves on its own).
sim::Affine fit_camera(const sim::Field& backward, const sim::MaskPlane& fresh);

} // namespace inkplay::motion

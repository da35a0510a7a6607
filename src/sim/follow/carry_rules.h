#pragma once
/// \file carry_rules.h
/// What a moving shot's carry takes (carry.h): the motion from one frame to the next
/// and the rules for the paper.

#include "sim/follow/motion_field.h"
#include "sim/follow/warp.h"
#include "sim/planes.h"
#include "sim/state.h"

#include <memory>

namespace inkplay::sim {

/// What moves frame n-1's paper onto frame n.
struct Carry {
    Plane dx, dy;    ///< backward, in sites: site (x, y) was at (x + dx, y + dy) a frame ago
    MaskPlane fresh; ///< 1 where that was hidden (or outside the frame): fresh paper, no ink
    Affine camera;   ///< the camera's part of the motion (screen now -> a frame ago)
    /// Where each site reads (dx, dy, fresh), when the vectors' check made it; else the
    /// carry makes it. (Made for dx, dy and fresh as they are: whoever changes them
    /// drops it.)
    std::shared_ptr<const Sampler> sampler;
};

enum class PaperFollow {
    content, ///< the paper moves with the picture (and regenerates where stretched)
    camera,  ///< with the camera's motion only: a global map
    screen,  ///< stays put (the thesis' sheet); the ink still moves
};

struct CarryRules {
    PaperFollow paper = PaperFollow::content;
    float stretch = 0.5f;      ///< paper stretched or squeezed by more (0.5: by half) regenerates
    int regenerate_frames = 8; ///< over this many frames
};

}  // namespace inkplay::sim

#pragma once
/// \file frame_pixels.h
/// One input frame as the model receives it: its colour and every optional layer
/// (water, glue, velocity, motion vectors, art direction's values, pigments, papers).

#include "sim/follow/motion_field.h"
#include "sim/paper/paper_blend.h"
#include "sim/planes.h"
#include "sim/site_params.h"

#include <array>
#include <optional>
#include <vector>

namespace inkplay::sim {

/// A frame as the colour pipeline hands it over: unpremultiplied RGB in the
/// display-referred working space, and whichever optional channels it carried.
struct FramePixels {
    std::array<Plane, 3> rgb;
    std::optional<Plane> alpha;
    std::optional<Plane> water;  ///< an EXR `water` layer wins over alpha * waterAmount
    std::optional<Plane> glue;   ///< an EXR `glue` layer wins over glueAmount
    long long clipped = 0;       ///< colour values above 1 (brighter than the paper), clipped by the stamp
    /// A velocity layer's push (velocityVectors), in pigment sites per step: imposed on
    /// the sites the frame deposits on, as initialVelocity is elsewhere.
    std::optional<std::array<Plane, 2>> velocity;
    /// The frame's motion vectors (motionVectors), for temporal follow.
    std::optional<FrameVectors> motion;
    /// Art direction (docs/art-direction.md): waterAmount and glueAmount per site, where
    /// a map or a matte gives them; a water or glue layer still wins.
    std::optional<Plane> water_amount, glue_amount;
    /// The other directed parameters' values per site, for the steps after this
    /// frame's deposit (SiteParams).
    SitePlanes site;
    /// A palette's pigments as the frame carries them (EXR `pigment.<name>`: each one's
    /// amount, premultiplied by alpha like colour), which win over the colour's fit;
    /// empty: the colour is fitted.
    std::vector<Plane> pigments;
    /// Papers inside objects and mattes, blended over the shot's own in order.
    std::vector<PaperLayer> papers;
};

}  // namespace inkplay::sim

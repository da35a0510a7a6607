#pragma once
/// \file stamp.h
/// What one input frame deposits on the surface layer (thesis 4.3.1): an amount of
/// water per site and the concentrations of the constituents it carries.

#include "sim/channels.h"
#include "sim/motion_field.h"
#include "sim/palette_fit.h"
#include "sim/paper_blend.h"
#include "sim/site_params.h"
#include "sim/planes.h"

#include <array>
#include <optional>
#include <vector>

namespace inkplay::sim {

struct Stamp {
    Stamp() = default;
    Stamp(int width, int height, Channels channels = {});
    int width() const { return water.width(); }
    int height() const { return water.height(); }

    Plane water;               ///< water to deposit before the receptivity mask
    std::vector<Plane> conc;   ///< concentration of each constituent in that water
    std::optional<std::array<Plane, 2>> velocity;  ///< per-site velocity (scaled units)
    /// Dry-brush (Curtis et al. 1997): above 0, the brush touches the paper only where
    /// its height is at least this; elsewhere nothing lands.
    float dry_brush_height = 0.f;
};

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

/// Thesis 4.3.1's alpha rules and the deposit amounts.
struct StampRules {
    bool alpha_from_image = false;            ///< black is transparent: alpha = max(R, G, B)
    std::optional<std::array<int, 3>> masking_colour;  ///< 8-bit RGB that is transparent
    bool invert_alpha = false;
    float water_amount = 1.f;                 ///< water per unit of alpha
    float glue_amount = 0.f;                  ///< glue concentration of deposited water
    /// A palette's fit (palette_fit.h): a pixel deposits the amounts of the palette's
    /// pigments that show its colour, instead of C = 1 - R per channel.
    std::shared_ptr<const PaletteTable> palette;
    /// Dry-brush: a brush carrying waterAmount below this touches only the paper's
    /// peaks, those of height >= 1 - waterAmount / dryBrushWater (0: off).
    float dry_brush_water = 0.f;
};

/// The alpha a frame deposits with, after the thesis' rules.
Plane resolve_alpha(const FramePixels& frame, const StampRules& rules);

/// Builds the stamp: pigment concentrations C = 1 - R ... (thesis eq. 6), the alpha
/// pigment at the frame's alpha, glue at glueAmount (or the glue layer), water at
/// alpha * waterAmount (or the water layer).
Stamp build_stamp(const FramePixels& frame, const StampRules& rules, Channels channels = {});

}  // namespace inkplay::sim

#pragma once
/// \file stamp.h
/// What one input frame deposits on the surface layer (thesis 4.3.1): an amount of
/// water per site and the concentrations of the constituents it carries.

#include "sim/channels.h"
#include "sim/planes.h"

#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace inkplay::sim {

struct FramePixels;   // frame_pixels.h
class PaletteTable;   // pigment/palette_fit.h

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

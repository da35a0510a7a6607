#pragma once
/// \file thumbnail.h
/// A map of the state as a small true-colour picture for the terminal (thesis 4.2.3's
/// number keys), with its min/mean/max.

#include "sim/render.h"

#include <string>

namespace inkplay::app {

struct MapStats {
    double min = 0, mean = 0, max = 0;
};

/// Of the map's value per site: the one channel, the length of a vector (velocity),
/// or the sum of the pigments.
MapStats map_stats(const sim::Aov& map);

/// `columns` characters wide; each character shows two sites stacked (upper half
/// block with foreground and background colours), values scaled min..max.
std::string terminal_thumbnail(const sim::Aov& map, int columns);

}  // namespace inkplay::app

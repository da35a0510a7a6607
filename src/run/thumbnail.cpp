#include "run/thumbnail.h"

#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cmath>

namespace inkplay::app {

namespace {

/// The map's one value at a site (see map_stats()).
float value_at(const sim::Aov& map, int x, int y)
{
    if (map.planes.size() == 1)
        return map.planes[0]->at(x, y);
    float sum = 0, sum2 = 0;
    for (const image::Plane* p : map.planes) {
        const float v = p->at(x, y);
        sum += v;
        sum2 += v * v;
    }
    return map.name == "velocity" ? std::sqrt(sum2) : sum;
}

/// Colour of a site: pigment maps as ink on paper (R = 1 - C ...), others grey.
void colour_at(const sim::Aov& map, int x, int y, const MapStats& s, int rgb[3])
{
    if (map.planes.size() == 3) {
        for (int c = 0; c < 3; ++c)
            rgb[c] = int(255.f * std::clamp(1.f - map.planes[c]->at(x, y), 0.f, 1.f));
        return;
    }
    const double range = s.max - s.min;
    const double t = range > 0 ? (value_at(map, x, y) - s.min) / range : 0.0;
    rgb[0] = rgb[1] = rgb[2] = int(255.0 * std::clamp(t, 0.0, 1.0));
}

}  // namespace

MapStats map_stats(const sim::Aov& map)
{
    const image::Plane& first = *map.planes.at(0);
    MapStats s{1e30, 0, -1e30};
    double total = 0;
    for (int y = 0; y < first.height(); ++y)
        for (int x = 0; x < first.width(); ++x) {
            const double v = value_at(map, x, y);
            s.min = std::min(s.min, v);
            s.max = std::max(s.max, v);
            total += v;
        }
    s.mean = total / (double(first.width()) * first.height());
    return s;
}

std::string terminal_thumbnail(const sim::Aov& map, int columns)
{
    using OIIO::Strutil::fmt::format;
    const image::Plane& first = *map.planes.at(0);
    const int w = first.width(), h = first.height();
    columns = std::max(1, std::min(columns, w));
    const double scale = double(w) / columns;
    const int rows = std::max(1, int(h / scale / 2));  // two sites per character cell
    const MapStats s = map_stats(map);
    std::string out = format("map {}: min {:.4g}  mean {:.4g}  max {:.4g}\n", map.name, s.min, s.mean, s.max);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < columns; ++c) {
            const int x = std::min(w - 1, int(c * scale));
            const int top = std::min(h - 1, int(2 * r * scale)), bottom = std::min(h - 1, int((2 * r + 1) * scale));
            int fg[3], bg[3];
            colour_at(map, x, top, s, fg);
            colour_at(map, x, bottom, s, bg);
            out += format("\033[38;2;{};{};{}m\033[48;2;{};{};{}m\u2580", fg[0], fg[1], fg[2], bg[0], bg[1], bg[2]);
        }
        out += "\033[0m\n";
    }
    return out;
}

}  // namespace inkplay::app

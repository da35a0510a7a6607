#include "sim/paper.h"

#include "sim/math.h"
#include "sim/rng.h"

#include <algorithm>
#include <cmath>

#include "sim/parallel.h"

namespace inkplay::sim {

namespace {
constexpr std::uint64_t kAlumStream = 0xa1;
constexpr std::uint64_t kPinningStream = 0xb2;

/// Distance from point p to the segment a-b.
float segment_distance(float px, float py, float ax, float ay, float bx, float by)
{
    const float dx = bx - ax, dy = by - ay;
    const float len2 = dx * dx + dy * dy;
    float t = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.f;
    t = clampf(t, 0.f, 1.f);
    const float cx = ax + t * dx - px, cy = ay + t * dy - py;
    return std::sqrt(cx * cx + cy * cy);
}

template <typename F> void for_each_row(int height, F&& f)
{
    parallel_for_index(size_t(height), [&](size_t y) { f(int(y)); });
}
}  // namespace

Plane generate_alum(int width, int height, std::uint64_t seed, float density)
{
    Plane out(width, height);
    for_each_row(height, [&](int y) {
        float* row = out.row(y);
        for (int x = 0; x < width; ++x) {
            float v = 0.f;
            // A pixel is lit by any dot centred within one site of it.
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int cx = x + dx, cy = y + dy;
                    if (random01(seed, cx, cy, kAlumStream) >= density)
                        continue;
                    const float brightness = 0.5f + 0.5f * random01(seed, cx, cy, kAlumStream + 1);
                    const float r = std::sqrt(float(dx * dx + dy * dy));
                    v = std::max(v, brightness * clampf(1.f - r / 1.5f, 0.f, 1.f));
                }
            row[x] = v;
        }
    });
    return out;
}

Plane generate_pinning(int width, int height, std::uint64_t seed, float density, float length)
{
    Plane out(width, height);
    const int cell = std::max(2, (int)std::ceil(length));
    for_each_row(height, [&](int y) {
        float* row = out.row(y);
        for (int x = 0; x < width; ++x) {
            const int cx0 = x / cell, cy0 = y / cell;
            float v = 0.f;
            // A segment never reaches past the cells next to its own.
            for (int cy = cy0 - 1; cy <= cy0 + 1; ++cy)
                for (int cx = cx0 - 1; cx <= cx0 + 1; ++cx) {
                    if (random01(seed, cx, cy, kPinningStream) >= density)
                        continue;
                    const float mx = (cx + random01(seed, cx, cy, kPinningStream + 1)) * cell;
                    const float my = (cy + random01(seed, cx, cy, kPinningStream + 2)) * cell;
                    const float angle = 3.14159265f * random01(seed, cx, cy, kPinningStream + 3);
                    const float half = 0.5f * length * (0.5f + 0.5f * random01(seed, cx, cy, kPinningStream + 4));
                    const float brightness = 0.6f + 0.4f * random01(seed, cx, cy, kPinningStream + 5);
                    const float ux = std::cos(angle) * half, uy = std::sin(angle) * half;
                    const float d = segment_distance(x + 0.5f, y + 0.5f, mx - ux, my - uy, mx + ux, my + uy);
                    v = std::max(v, brightness * clampf(1.f - d / 0.9f, 0.f, 1.f));
                }
            row[x] = v;
        }
    });
    return out;
}

Plane tile_texture(const Plane& tile, int width, int height)
{
    Plane out(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            out.at(x, y) = tile.at(x % tile.width(), y % tile.height());
    return out;
}

}  // namespace inkplay::sim

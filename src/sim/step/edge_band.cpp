#include "sim/step/edge_band.h"

#include "image/vector_clones.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace inkplay::sim {

EdgeBandKernel edge_band_kernel(float sigma)
{
    EdgeBandKernel k;
    k.radius = std::clamp(int(std::ceil(2.5f * sigma)), 1, kEdgeBandMaxRadius);
    double sum = 0;
    double w[2 * kEdgeBandMaxRadius + 1];
    for (int n = -k.radius; n <= k.radius; ++n)
        sum += w[k.radius + n] = std::exp(-0.5 * double(n) * double(n) / (double(sigma) * double(sigma)));
    // Along a straight edge, the sites at distance s >= 1 inside it see the dry sites
    // at distance n >= s of them: the band sums to sum_{n >= 1} n g(n) of a full row.
    double along = 0;
    for (int n = -k.radius; n <= k.radius; ++n) {
        k.g[k.radius + n] = float(w[k.radius + n] / sum);
        along += n > 0 ? double(n) * w[k.radius + n] / sum : 0.0;
    }
    k.scale = float(double(exposure(1, 2)) / along);
    return k;
}

INKPLAY_VECTOR_CLONES
void edge_band(const State& st, const Plane& rho_start, const EdgeBandKernel& kernel, Plane& band, Tile tile)
{
    const int r = kernel.radius, width = st.width(), height = st.height();
    const int x0 = tile.x0 - r, span = (tile.x1 - tile.x0) + 2 * r;  // the tile's columns and the band's reach
    const int rows = (tile.y1 - tile.y0) + 2 * r;
    const int w = tile.x1 - tile.x0;
    // dry: each row of the reach, 0 or 1 (0 outside a closed canvas)
    std::vector<float> dry(size_t(rows) * size_t(span));
    const bool whole_rows = !st.periodic && x0 >= 0 && x0 + span <= width;
    long dry_sites = 0;
    for (int j = 0; j < rows; ++j) {
        float* d = dry.data() + size_t(j) * size_t(span);
        int y = tile.y0 - r + j;
        if (st.periodic)
            y = (y % height + height) % height;
        else if (y < 0 || y >= height) {
            std::fill(d, d + span, 0.f);
            continue;
        }
        const float* rho = rho_start.row(y);
        int count = 0;
        if (whole_rows) {
            const float* at = rho + x0;
#pragma GCC ivdep
            for (int i = 0; i < span; ++i) {
                const bool is_dry = !(at[i] > 0.f);
                d[i] = is_dry ? 1.f : 0.f;
                count += int(is_dry);
            }
        } else {
            for (int i = 0; i < span; ++i) {
                int x = x0 + i;
                const bool inside = st.periodic || (x >= 0 && x < width);
                x = st.periodic ? (x % width + width) % width : std::clamp(x, 0, width - 1);
                const bool is_dry = inside && !(rho[x] > 0.f);
                d[i] = is_dry ? 1.f : 0.f;
                count += int(is_dry);
            }
        }
        dry_sites += count;
    }
    if (dry_sites == 0) {  // (most of a wet area: no dry paper within reach)
        for (int y = tile.y0; y < tile.y1; ++y)
            std::fill(band.row(y) + tile.x0, band.row(y) + tile.x1, 0.f);
        return;
    }
    // across: each row's horizontal sums at the tile's columns
    std::vector<float> across(size_t(rows) * size_t(w));
    for (int j = 0; j < rows; ++j) {
        float* sums = across.data() + size_t(j) * size_t(w);
        const float* d = dry.data() + size_t(j) * size_t(span);
        // (the taps in mirrored pairs, so that a mirrored stain gets mirrored bits)
        const float* centre = d + r;
#pragma GCC ivdep
        for (int x = 0; x < w; ++x)
            sums[x] = kernel.g[r] * centre[x];
        for (int n = 1; n <= r; ++n) {
            const float g = kernel.g[r + n];
            const float *left = centre - n, *right = centre + n;
#pragma GCC ivdep
            for (int x = 0; x < w; ++x)
                sums[x] += g * (left[x] + right[x]);
        }
    }
    const float self = kernel.g[r] * kernel.g[r];
    for (int y = tile.y0; y < tile.y1; ++y) {
        float* out = band.row(y) + tile.x0;
        const float* own = rho_start.row(y) + tile.x0;
        const float* centre = across.data() + size_t(y - tile.y0 + r) * size_t(w);  // row y
#pragma GCC ivdep
        for (int x = 0; x < w; ++x)
            out[x] = kernel.g[r] * centre[x];
        for (int n = 1; n <= r; ++n) {
            const float g = kernel.g[r + n];
            const float *up = centre - size_t(n) * size_t(w), *down = centre + size_t(n) * size_t(w);
#pragma GCC ivdep
            for (int x = 0; x < w; ++x)
                out[x] += g * (up[x] + down[x]);
        }
        const float scale = kernel.scale;
#pragma GCC ivdep
        for (int x = 0; x < w; ++x)  // (the site's own dryness is not a side)
            out[x] = scale * std::max(out[x] - (own[x] > 0.f ? 0.f : self), 0.f);
    }
}

}  // namespace inkplay::sim

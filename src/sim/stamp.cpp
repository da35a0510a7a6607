#include "sim/stamp.h"

#include "common/error.h"
#include "sim/frame_pixels.h"
#include "sim/math.h"
#include "sim/pigment/palette_fit.h"
#include "sim/planes.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace inkplay::sim {

Stamp::Stamp(int width, int height, Channels ch) : water(width, height)
{
    for (int c = 0; c < ch.count(); ++c)
        conc.emplace_back(width, height);
}

namespace {

constexpr int kRowsPerBand = 16;

/// Runs row(y) for every row of an h-row frame, bands of rows on the worker threads
/// (each row is written by one call only, so the result does not depend on them).
template <typename Row>
void for_each_row(int h, Row&& row)
{
    parallel_for_index(size_t((h + kRowsPerBand - 1) / kRowsPerBand), [&](size_t band) {
        const int y0 = int(band) * kRowsPerBand;
        for (int y = y0; y < std::min(h, y0 + kRowsPerBand); ++y)
            row(y);
    });
}

/// Row y of the alpha the frame deposits with (thesis 4.3.1's rules).
void alpha_row(const FramePixels& frame, const StampRules& rules, int y, float* a)
{
    const int w = frame.rgb[0].width();
    const float* r = frame.rgb[0].row(y);
    const float* g = frame.rgb[1].row(y);
    const float* b = frame.rgb[2].row(y);
    for (int x = 0; x < w; ++x) {
        float v = 1.f;
        if (rules.alpha_from_image) {
            v = clampf(std::max({r[x], g[x], b[x]}), 0.f, 1.f);
        } else if (rules.masking_colour) {
            const auto& m = *rules.masking_colour;
            auto byte = [](float f) { return (int)std::lround(clampf(f, 0.f, 1.f) * 255.f); };
            v = (byte(r[x]) == m[0] && byte(g[x]) == m[1] && byte(b[x]) == m[2]) ? 0.f : 1.f;
        } else if (frame.alpha) {
            v = clampf(frame.alpha->row(y)[x], 0.f, 1.f);
        }
        a[x] = rules.invert_alpha ? 1.f - v : v;
    }
}

}  // namespace

Plane resolve_alpha(const FramePixels& frame, const StampRules& rules)
{
    const int w = frame.rgb[0].width(), h = frame.rgb[0].height();
    Plane alpha(w, h, Plane::Uninitialized{});  // every site written below (padding unread)
    for_each_row(h, [&](int y) { alpha_row(frame, rules, y, alpha.row(y)); });
    return alpha;
}

namespace {

/// A row's water: the frame's water layer, else alpha times waterAmount (per site where
/// art direction gives it).
void water_row(const FramePixels& frame, const StampRules& rules, int y, const float* a, float* water, int w)
{
    if (frame.water) {
        const float* layer = frame.water->row(y);
        for (int x = 0; x < w; ++x)
            water[x] = std::max(layer[x], 0.f);
    } else if (frame.water_amount) {
        const float* amount = frame.water_amount->row(y);
        for (int x = 0; x < w; ++x)
            water[x] = a[x] * amount[x];
    } else {
        for (int x = 0; x < w; ++x)
            water[x] = a[x] * rules.water_amount;
    }
}

/// A row's pigment concentrations: the frame's own amounts, a palette's fit of its
/// colour, or C = 1 - R ... (thesis eq. 6) at its coverage, each carried in the water
/// (`per_water`: alpha / water).
void pigment_rows(const FramePixels& frame, const StampRules& rules, Channels ch, int y, const float* water,
                  const float* per_water, Stamp& stamp, int w)
{
    if (!frame.pigments.empty()) {
        // The frame's own amounts (premultiplied) in its water.
        for (int c = 0; c < ch.pigments; ++c) {
            const float* amount = frame.pigments[size_t(c)].row(y);
            float* conc = stamp.conc[size_t(c)].row(y);
            for (int x = 0; x < w; ++x)
                conc[x] = water[x] > 0.f ? std::max(amount[x], 0.f) / water[x] : 0.f;
        }
    } else if (rules.palette) {
        // The palette's amounts that show the pixel's colour (docs/pigments.md).
        const int n = rules.palette->pigments();
        const float *r = frame.rgb[0].row(y), *g = frame.rgb[1].row(y), *b = frame.rgb[2].row(y);
        float amounts[Palette::kMaxPigments];
        for (int x = 0; x < w; ++x) {
            if (!(per_water[x] > 0.f)) {  // no coverage (most of a frame): no fit, no pigment
                for (int c = 0; c < n; ++c)
                    stamp.conc[c].row(y)[x] = 0.f;  // (the bits of amounts x 0: the amounts are >= 0)
                continue;
            }
            rules.palette->amounts({r[x], g[x], b[x]}, amounts);
            for (int c = 0; c < n; ++c)
                stamp.conc[c].row(y)[x] = amounts[c] * per_water[x];
        }
    } else {
        for (int c = 0; c < 3 && c < ch.pigments; ++c) {
            const float* rgb = frame.rgb[c].row(y);
            float* conc = stamp.conc[c].row(y);
            for (int x = 0; x < w; ++x)
                conc[x] = clampf(1.f - rgb[x], 0.f, 1.f) * per_water[x];
        }
        for (int c = 3; c < ch.pigments; ++c)  // pigments past CMY: none in a frame
            std::fill(stamp.conc[c].row(y), stamp.conc[c].row(y) + w, 0.f);
    }
}

/// A row's glue: the frame's glue layer, else glueAmount (per site where art direction
/// gives it).
void glue_row(const FramePixels& frame, const StampRules& rules, int y, float* glue, int w)
{
    if (frame.glue) {
        const float* layer = frame.glue->row(y);
        for (int x = 0; x < w; ++x)
            glue[x] = std::max(layer[x], 0.f);
    } else if (frame.glue_amount) {
        std::copy(frame.glue_amount->row(y), frame.glue_amount->row(y) + w, glue);
    } else {
        std::fill(glue, glue + w, rules.glue_amount);
    }
}

}  // namespace

Stamp build_stamp(const FramePixels& frame, const StampRules& rules, Channels ch)
{
    const int w = frame.rgb[0].width(), h = frame.rgb[0].height();
    if (!frame.pigments.empty() && int(frame.pigments.size()) != ch.pigments)
        throw Error(ErrorKind::internal, "a frame's pigments differ in number from the pigments carried");
    if (frame.pigments.empty() && rules.palette && rules.palette->pigments() != ch.pigments)
        throw Error(ErrorKind::internal, "a palette of another size than the pigments carried");
    // Every site of every plane is written below; deposit() reads no padding.
    Stamp stamp;
    stamp.water = Plane(w, h, Plane::Uninitialized{});
    for (int c = 0; c < ch.count(); ++c)
        stamp.conc.emplace_back(w, h, Plane::Uninitialized{});
    for_each_row(h, [&](int y) {
        std::vector<float> alpha(static_cast<size_t>(w));  // (a row: cheap next to the row's work)
        float* a = alpha.data();
        alpha_row(frame, rules, y, a);
        float* water = stamp.water.row(y);
        water_row(frame, rules, y, a, water, w);
        // A pixel deposits the pigment of its colour at its coverage alpha, and the alpha
        // pigment at alpha: amounts, carried in its water as concentrations (amount /
        // water), so that where the ink stays, it shows the pixel's colour whatever water
        // carried it (render.h).
        std::vector<float> per_water_row(static_cast<size_t>(w));
        float* per_water = per_water_row.data();
        for (int x = 0; x < w; ++x)
            per_water[x] = water[x] > 0.f ? a[x] / water[x] : 0.f;
        pigment_rows(frame, rules, ch, y, water, per_water, stamp, w);
        glue_row(frame, rules, y, stamp.conc[ch.glue()].row(y), w);
        if (ch.alpha_pigment)
            std::copy(per_water, per_water + w, stamp.conc[ch.alpha()].row(y));
    });
    stamp.velocity = frame.velocity;
    if (rules.dry_brush_water > 0.f)
        stamp.dry_brush_height = std::clamp(1.f - rules.water_amount / rules.dry_brush_water, 0.f, 1.f);
    return stamp;
}

}  // namespace inkplay::sim

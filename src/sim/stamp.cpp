#include "sim/stamp.h"

#include "sim/math.h"

#include <cmath>

namespace inkplay::sim {

Stamp::Stamp(int width, int height, Channels ch) : water(width, height)
{
    for (int c = 0; c < ch.count(); ++c)
        conc.emplace_back(width, height);
}

Plane resolve_alpha(const FramePixels& frame, const StampRules& rules)
{
    const int w = frame.rgb[0].width(), h = frame.rgb[0].height();
    Plane alpha(w, h);
    for (int y = 0; y < h; ++y) {
        const float* r = frame.rgb[0].row(y);
        const float* g = frame.rgb[1].row(y);
        const float* b = frame.rgb[2].row(y);
        float* a = alpha.row(y);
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
    return alpha;
}

Stamp build_stamp(const FramePixels& frame, const StampRules& rules, Channels ch)
{
    const int w = frame.rgb[0].width(), h = frame.rgb[0].height();
    Stamp stamp(w, h, ch);
    const Plane alpha = resolve_alpha(frame, rules);
    for (int y = 0; y < h; ++y) {
        const float* a = alpha.row(y);
        float* water = stamp.water.row(y);
        for (int x = 0; x < w; ++x) {
            water[x] = frame.water ? std::max(frame.water->row(y)[x], 0.f)
                                   : a[x] * rules.water_amount;
            for (int c = 0; c < 3 && c < ch.pigments; ++c)  // thesis eq. 6: CMY = 1 - RGB
                stamp.conc[c].row(y)[x] = clampf(1.f - frame.rgb[c].row(y)[x], 0.f, 1.f);
            stamp.conc[ch.glue()].row(y)[x] =
                frame.glue ? std::max(frame.glue->row(y)[x], 0.f) : rules.glue_amount;
            stamp.conc[ch.alpha()].row(y)[x] = a[x];
        }
    }
    return stamp;
}

void unpremultiply(std::array<Plane, 3>& rgb, const Plane& alpha)
{
    for (int y = 0; y < alpha.height(); ++y)
        for (int x = 0; x < alpha.width(); ++x) {
            const float a = alpha.at(x, y);
            for (int c = 0; c < 3; ++c)
                rgb[c].at(x, y) = a > 0.f ? rgb[c].at(x, y) / a : 0.f;
        }
}

}  // namespace inkplay::sim

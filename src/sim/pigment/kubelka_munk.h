#pragma once
/// \file kubelka_munk.h
/// Kubelka-Munk optics of pigment layers (Curtis et al. 1997 §5.1-5.2; docs/pigments.md):
/// a layer of thickness x with absorption K and scattering S per unit thickness
/// reflects R and transmits T; layers stack, and a stack lies on the paper. One colour
/// channel at a time, in linear light. Built from exp2_exact_everywhere and IEEE
/// square roots and divisions only, so that a vectorised render gives the scalar bits.

#include "sim/exp_log.h"

#include <algorithm>
#include <cmath>

namespace inkplay::sim::km {

struct Layer {
    float r = 0.f; ///< reflectance
    float t = 1.f; ///< transmittance
};

/// Curtis' closed form with a = 1 + K/S, b = sqrt(a^2 - 1), c = a sinh(bSx) + b cosh(bSx):
/// R = sinh(bSx) / c, T = b / c. Multiplied through by S (bS = sqrt(K^2 + 2KS)) it
/// holds for S = 0 as well (R = 0, T = e^-Kx: Beer-Lambert); where bS vanishes (K = 0)
/// its limit R = Sx / (1 + Sx), T = 1 / (1 + Sx) is taken. Both sides computed, then
/// selected: branch-free.
[[gnu::always_inline]] inline Layer layer(float k, float s, float x)
{
    const float beta = std::sqrt(k * k + 2.f * k * s);  // b S
    // (Past q = 40 the layer is opaque to float precision: e^q would overflow below.)
    const float q = std::min(beta * x, 40.f);
    const float e = exp2_exact_everywhere(q * 1.4426950f), inv_e = 1.f / e;
    const float sinh_q = 0.5f * (e - inv_e), cosh_q = 0.5f * (e + inv_e);
    const float d = (s + k) * sinh_q + beta * cosh_q;  // c S
    const float sx = s * x, scattering_only = 1.f / (1.f + sx);
    const bool absorbs = beta > 1e-12f;
    return {absorbs ? s * sinh_q / d : sx * scattering_only, absorbs ? beta / d : scattering_only};
}

/// `top` over `bottom` (Curtis eq. for optical compositing): the light bounces between
/// them, R = R1 + T1^2 R2 / (1 - R1 R2), T = T1 T2 / (1 - R1 R2).
[[gnu::always_inline]] inline Layer stack(const Layer& top, const Layer& bottom)
{
    const float bounce = 1.f / (1.f - top.r * bottom.r);
    return {top.r + top.t * top.t * bottom.r * bounce, top.t * bottom.t * bounce};
}

/// The reflectance of `top` lying on an opaque ground of reflectance `ground` (paper).
[[gnu::always_inline]] inline float over(const Layer& top, float ground)
{
    return stack(top, Layer{ground, 0.f}).r;
}

}  // namespace inkplay::sim::km

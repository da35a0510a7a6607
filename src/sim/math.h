#pragma once
/// \file math.h
/// Scalar helpers with the GLSL meanings MoXi's equations are written in.

#include <algorithm>

namespace inkplay::sim {

inline float clampf(float v, float lo, float hi) { return std::min(std::max(v, lo), hi); }
inline float lerpf(float a, float b, float t) { return a + (b - a) * t; }

/// GLSL smoothstep; an empty edge range (e0 == e1) is a step at e0.
inline float smoothstep(float e0, float e1, float x)
{
    if (e1 <= e0)
        return x < e0 ? 0.f : 1.f;
    const float t = clampf((x - e0) / (e1 - e0), 0.f, 1.f);
    return t * t * (3.f - 2.f * t);
}

}  // namespace inkplay::sim

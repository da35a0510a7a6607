#pragma once
/// \file math.h
/// Scalar helpers with the GLSL meanings MoXi's equations are written in, and the
/// kernels' compile-time unrolling.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <utility>

namespace inkplay::sim {

inline float clampf(float v, float lo, float hi) { return std::min(std::max(v, lo), hi); }
inline float lerpf(float a, float b, float t) { return a + (b - a) * t; }

/// `c ? a : b` as bit operations: always both computed, no branch the vectoriser
/// would have to if-convert (it will not turn a store it thinks conditional into an
/// unconditional one, and a conditional one becomes a masked store: microcoded, slow).
/// Exactly the bits of a or of b.
[[gnu::always_inline]] inline float select(bool c, float a, float b)
{
    const std::uint32_t m = 0u - std::uint32_t(c);
    return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & m) | (std::bit_cast<std::uint32_t>(b) & ~m));
}

/// `c ? a : 0` as one bit operation (select with a zero).
[[gnu::always_inline]] inline float keep_if(bool c, float a)
{
    return std::bit_cast<float>(std::bit_cast<std::uint32_t>(a) & (0u - std::uint32_t(c)));
}

/// f(k) for k = 0 .. N-1, each k a compile-time constant (std::integral_constant):
/// an unrolled loop that the vectoriser sees as straight-line code (a loop inside
/// the loop it vectorises, or a branch, would keep that loop scalar).
template <int N, typename F> [[gnu::always_inline]] inline void unrolled(F&& f)
{
    [&]<int... K>(std::integer_sequence<int, K...>) __attribute__((always_inline))
    {
        (f(std::integral_constant<int, K>{}), ...);
    }
    (std::make_integer_sequence<int, N>{});
}

/// GLSL smoothstep; an empty edge range (e0 == e1) is a step at e0.
inline float smoothstep(float e0, float e1, float x)
{
    if (e1 <= e0)
        return x < e0 ? 0.f : 1.f;
    const float t = clampf((x - e0) / (e1 - e0), 0.f, 1.f);
    return t * t * (3.f - 2.f * t);
}

}  // namespace inkplay::sim

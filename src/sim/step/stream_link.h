#pragma once
/// \file stream_link.h
/// The arithmetic of streaming (eq. 9) shared by the plain pull (stream.cpp) and the
/// fast in-place link pass (fast/stream.cpp), so that both give the same bits; and
/// the fixed-order sum the books of the row kernels use.

#include "sim/math.h"

namespace inkplay::sim {

/// Eq. 9 for one link: the link's kappa is the mean of its two sites, clamped to
/// [0, 1] so that both weights stay non-negative. (The mean is symmetric: a + b == b + a
/// exactly, so both directions of a link see the same kbar whichever site is "here".)
/// Streaming moves water and loses none: evaporation, at the boundary too, is the
/// macroscopic update's (docs/model.md, "Evaporation").
[[gnu::always_inline]] inline float pull(float kappa_here, float kappa_there, float f_back, float f_from)
{
    const float kbar = clampf(0.5f * (kappa_here + kappa_there), 0.f, 1.f);
    return kbar * f_back + (1.f - kbar) * f_from;
}

/// The net water the same link carries from `there` into `here` (link_flux.h): what
/// of f_from crosses, less what of f_back does.
[[gnu::always_inline]] inline float link_flux(float kappa_here, float kappa_there, float f_back, float f_from)
{
    const float kbar = clampf(0.5f * (kappa_here + kappa_there), 0.f, 1.f);
    return (1.f - kbar) * (f_from - f_back);
}

/// sum(term(j)) for j < n in a fixed order: sixteen interleaved partial sums (site j
/// into sum j mod 16), then added left to right. Deterministic on every machine
/// (the order is the code's, not the vector width's), and sixteen additions in
/// flight, in two vectors, instead of one chain of dependent additions.
template <typename Term> [[gnu::always_inline]] inline double ordered_sum(int n, Term&& term)
{
    constexpr int k = 16;
    double part[k] = {};
    int j = 0;
    for (; j + k <= n; j += k)
        for (int i = 0; i < k; ++i)
            part[i] += term(j + i);
    for (; j < n; ++j)
        part[j % k] += term(j);
    double total = 0;
    for (int i = 0; i < k; ++i)
        total += part[i];
    return total;
}

/// A row's losses, in ordered_sum's order.
[[gnu::always_inline]] inline double row_sum(const float* v, int n)
{
    return ordered_sum(n, [v](int j) { return double(v[j]); });
}

}  // namespace inkplay::sim

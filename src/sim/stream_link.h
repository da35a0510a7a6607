#pragma once
/// \file stream_link.h
/// The arithmetic of streaming (eq. 9) shared by the plain pull (stream.cpp) and the
/// fast in-place link pass (fast/stream.cpp), so that both give the same bits.

#include "sim/math.h"

namespace inkplay::sim {

/// Eq. 9 for one link: the link's kappa is the mean of its two sites, clamped to
/// [0, 1] so that both weights stay non-negative; water bounced by a pinning site
/// loses epsilon_b (MoXi's boundary evaporation, which darkens the stain's edge).
/// `loss` receives what evaporated. (The mean is symmetric: a + b == b + a exactly,
/// so both directions of a link see the same kbar whichever site is "here".)
[[gnu::always_inline]] inline float pull(float kappa_here, float kappa_there, float pinned_link, float f_back,
                                         float f_from, float epsilon_b, float& loss)
{
    const float kbar = clampf(0.5f * (kappa_here + kappa_there), 0.f, 1.f);
    const float bounced = kbar * f_back;
    loss = epsilon_b * bounced * pinned_link;  // pinned_link is 0 or 1: no branch, same bits
    return (bounced - loss) + (1.f - kbar) * f_from;
}

/// A row's losses in a fixed order (four interleaved partial sums, then added
/// left to right): deterministic, and four additions in flight instead of one.
[[gnu::always_inline]] inline double row_sum(const float* v, int n)
{
    double part[4] = {0, 0, 0, 0};
    int x = 0;
    for (; x + 4 <= n; x += 4)
        for (int k = 0; k < 4; ++k)
            part[k] += double(v[x + k]);
    for (; x < n; ++x)
        part[x & 3] += double(v[x]);
    return ((part[0] + part[1]) + part[2]) + part[3];
}

}  // namespace inkplay::sim

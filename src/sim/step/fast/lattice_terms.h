#pragma once
/// \file fast/lattice_terms.h
/// The lattice sums of the fast kernels without their terms of a zero lattice
/// component. The plain phases write sum_i e_i f_i, and with -ffp-contract=off and
/// no -ffast-math the compiler must multiply and add 0 x f_i (it cannot know f_i is
/// finite): six of the eighteen terms of a momentum, half of the equilibria's e.u.
/// Leaving them out gives the same bits for finite values: 0 x f_i is an exact +-0,
/// and adding +-0 to a partial sum leaves it as it is unless the sum is -0, which a
/// sum started at +0 never is (x + y is -0 only if both are -0). (A non-finite f_i
/// means the step has diverged: the macroscopic guard stops the run.)
/// tests/unit/sim_fast_path_test.cpp compares every plane with the plain phases.

#include "sim/step/lattice.h"

#include <utility>

namespace inkplay::sim::fast {

/// sum + c x value for a lattice component c in {-1, 0, 1}.
template <int C> [[gnu::always_inline]] inline float plus_term(float sum, float value)
{
    if constexpr (C == 0)
        return sum;
    else if constexpr (C > 0)
        return sum + value;
    else
        return sum - value;
}

/// sum_i ex_i fi[i] and sum_i ey_i fi[i], left to right from +0 as the plain phases add.
template <int... I>
[[gnu::always_inline]] inline void momentum(const float* fi, float& mx, float& my, std::integer_sequence<int, I...>)
{
    float x = 0.f, y = 0.f;
    ((x = plus_term<d2q9::ex[I]>(x, fi[I])), ...);
    ((y = plus_term<d2q9::ey[I]>(y, fi[I])), ...);
    mx = x;
    my = y;
}

/// = sim::equilibrium(I, ...), e_I . u without its zero terms.
template <int I>
[[gnu::always_inline]] inline float equilibrium(float rho, float rho0_psi, float ux, float uy)
{
    constexpr int ex = d2q9::ex[I], ey = d2q9::ey[I];
    float eu;
    if constexpr (ex == 0)
        eu = plus_term<ey>(0.f, uy);
    else
        eu = plus_term<ey>(ex > 0 ? ux : -ux, uy);
    const float uu = ux * ux + uy * uy;
    return d2q9::w[I] * (rho + rho0_psi * (3.f * eu + 4.5f * eu * eu - 1.5f * uu));
}

}  // namespace inkplay::sim::fast

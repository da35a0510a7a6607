// floats_to_halves and halves_to_floats against Imath::half, the conversions OIIO
// makes when it writes or reads a half file itself: the same bits for every value
// that matters.

#include "io/half_pixels.h"

#include <doctest/doctest.h>

#include <Imath/half.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace {

/// Floats where rounding is decided: every half value, the midpoints between
/// neighbouring halves (ties go to even) and the floats just either side of them,
/// overflow and underflow, and random bit patterns over the whole range.
std::vector<float> hard_floats()
{
    std::vector<float> v;
    for (std::uint32_t bits = 0; bits < 0x7c00; ++bits) {  // finite, non-negative halves
        Imath::half lo, hi;
        lo.setBits(std::uint16_t(bits));
        hi.setBits(std::uint16_t(bits + 1));
        const float a = float(lo), mid = 0.5f * (float(lo) + float(hi));
        for (float f : {a, mid, std::nextafter(mid, 0.f), std::nextafter(mid, 1e9f)})
            for (float s : {f, -f})
                v.push_back(s);
    }
    for (float f : {65504.f, 65519.f, 65520.f, 1e6f, std::numeric_limits<float>::infinity(), 1e-8f, 3e-8f,
                    std::numeric_limits<float>::denorm_min(), 0.f, -0.f})
        v.push_back(f);
    std::mt19937 rng(7);
    for (int i = 0; i < 200000; ++i) {
        const float f = std::bit_cast<float>(std::uint32_t(rng()));
        if (!std::isnan(f))
            v.push_back(f);
    }
    return v;
}

}  // namespace

TEST_CASE("float_to_half_gives_imaths_bits_for_every_rounding_case")
{
    const std::vector<float> in = hard_floats();
    std::vector<std::uint16_t> out(in.size());
    inkplay::io::floats_to_halves(in.data(), out.data(), in.size());
    size_t differ = 0;
    for (size_t i = 0; i < in.size(); ++i)
        if (out[i] != Imath::half(in[i]).bits() && differ++ < 5)
            MESSAGE("float ", in[i], " (bits ", std::bit_cast<std::uint32_t>(in[i]), "): ", out[i], " vs Imath ",
                    Imath::half(in[i]).bits());
    CHECK(differ == 0);
    CHECK(in.size() > 300000);
}

TEST_CASE("float_to_half_keeps_nan_a_nan")
{
    const float in[2] = {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN()};
    std::uint16_t out[2];
    inkplay::io::floats_to_halves(in, out, 2);
    for (std::uint16_t h : out) {
        Imath::half x;
        x.setBits(h);
        CHECK(x.isNan());
    }
}

TEST_CASE("half_to_float_gives_imaths_value_for_every_half")
{
    std::vector<std::uint16_t> in(65536);
    for (std::uint32_t bits = 0; bits < in.size(); ++bits)
        in[bits] = std::uint16_t(bits);
    std::vector<float> out(in.size());
    inkplay::io::halves_to_floats(in.data(), out.data(), in.size());
    size_t differ = 0;
    for (size_t i = 0; i < in.size(); ++i) {
        Imath::half h;
        h.setBits(in[i]);
        const bool same = h.isNan() ? std::isnan(out[i]) : std::bit_cast<std::uint32_t>(out[i])
                                                               == std::bit_cast<std::uint32_t>(float(h));
        if (!same && differ++ < 5)
            MESSAGE("half bits ", in[i], ": ", out[i], " vs Imath ", float(h));
    }
    CHECK(differ == 0);
}

#pragma once
/// \file channels.h
/// The constituents carried by water: the pigments (C, M, Y by default), then glue,
/// then the thesis' "alpha pigment" (section 4.3.1). The pigment count is a run-time
/// size so that several-pigment models can grow it without touching the kernels.
/// The alpha pigment is carried where something reads it: the thesis' render (the
/// ink's amount) and follow's refresh (the amount a frame's colour is relaxed at); a
/// palette's Kubelka-Munk render reads the pigments only, so a palette shot that
/// accumulates carries none (docs/pigments.md "Cost").

namespace inkplay::sim {

struct Channels {
    int pigments = 3;
    bool alpha_pigment = true;
    constexpr int glue() const { return pigments; }
    /// The alpha pigment's index, -1 where it is not carried.
    constexpr int alpha() const { return alpha_pigment ? pigments + 1 : -1; }
    constexpr int count() const { return pigments + 1 + (alpha_pigment ? 1 : 0); }
    constexpr bool operator==(const Channels&) const = default;
};

}  // namespace inkplay::sim

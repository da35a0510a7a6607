#pragma once
/// \file channels.h
/// The constituents carried by water: the pigments (C, M, Y by default), then glue,
/// then the thesis' "alpha pigment" (section 4.3.1). The pigment count is a run-time
/// size so that several-pigment models can grow it without touching the kernels.

namespace inkplay::sim {

struct Channels {
    int pigments = 3;
    constexpr int glue() const { return pigments; }
    constexpr int alpha() const { return pigments + 1; }
    constexpr int count() const { return pigments + 2; }
};

}  // namespace inkplay::sim

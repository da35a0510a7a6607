#pragma once
/// \file half_pixels.h
/// Float to IEEE half and back. To half: the conversion OIIO/Imath make when a half file is written
/// (round to nearest even, overflow to infinity, subnormals kept), done by us so that
/// it runs vectorised (F16C where the CPU has it): OIIO 2.4 as Debian builds it
/// converts one value at a time, a fifth of a frame's time at HD. Same bits (tested
/// against Imath::half).

#include <cstddef>
#include <cstdint>

namespace inkplay::io {

void floats_to_halves(const float* in, std::uint16_t* out, size_t n);

/// Half to float, exact; for reading half files, where OIIO 2.4's own conversion
/// (value by value) took twice as long as decompressing the frame.
void halves_to_floats(const std::uint16_t* in, float* out, size_t n);

}  // namespace inkplay::io

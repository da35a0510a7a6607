#pragma once
/// \file link_flux.h
/// The water each lattice link carried in a step's streaming: what streaming
/// records (stream.cpp, fast/stream.cpp) and the pigment transport reads
/// (transport.h), so that pigment moves exactly as the water did.

#include "sim/planes.h"

#include <array>

namespace inkplay::sim {

/// The owned links: site x owns its link to x - e_d for d in kLinkDirections (the
/// fast streaming's owned directions, fast/kernels.h), so every link has one owner.
inline constexpr int kLinkDirections[4] = {2, 3, 6, 7};  ///< e = (1,0), (0,1), (1,1), (-1,1)

/// The index j of direction i in kLinkDirections; -1 if i is not an owned direction.
constexpr int owned_link(int i)
{
    for (int j = 0; j < 4; ++j)
        if (kLinkDirections[j] == i)
            return j;
    return -1;
}

/// Net water that crossed each owned link in the last streaming: plane j at site x is
/// the water that went from x - e_d into x (negative: from x out to x - e_d), d =
/// kLinkDirections[j]. Zero across a wall.
using LinkFlux = std::array<Plane, 4>;

/// The transport's working planes (not part of the state: each step writes them
/// before it reads them).
struct TransportScratch {
    LinkFlux flux;
    Plane share;  ///< per site: the share of its water's pigment that leaves with it
    void need(int width, int height);
};

}  // namespace inkplay::sim

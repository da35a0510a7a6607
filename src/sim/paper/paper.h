#pragma once
/// \file paper.h
/// The paper (docs/model.md "Paper"): MoXi's fibre network, generated. Fibres are
/// smooth curves of random position, orientation, length, width and curl, tapering
/// at their ends, laid with a cloudy formation (flocculation); their density is the grain G that blocks the flow
/// (eq. 10), the fibres and short fragments of them ("fines") wick, so the pinning
/// texture P, the paper's resistance to wetting (eq. 13), is low along them and high
/// in the voids; sizing makes the alum dots A, and fibre density with a felt-like
/// surface the relief (Curtis' height field h: evaporation, granulation, dry-brush). Sizes are in millimetres and the recipe's pixel
/// density turns them into sites, so frames of one shot at HD and at 4K (twice the
/// density) see the same paper. Every texture is periodic (the canvas tiles without
/// a seam) and a pure function of the seed, the recipe and the size: the same bits
/// for any thread count.

#include "sim/planes.h"

#include <cstdint>
#include <vector>

namespace inkplay::sim {

struct PaperRecipe {
    float dpi = 200;                 ///< sites per inch of paper
    // Fibres (the grain)
    float fibre_density = 4;         ///< fibres per mm^2
    float fibre_length = 1.5f;       ///< median length, mm
    float fibre_length_spread = 0.5f;  ///< log-normal sigma of the length
    float fibre_width = 0.04f;       ///< mm (thinner than a site: drawn fainter)
    float fibre_curl = 0.12f;        ///< mean curl index: contour length / end-to-end distance - 1
    float fibre_alignment = 0;       ///< 0 any orientation .. 1 all along the machine direction
    float machine_direction = 0;     ///< degrees from the x axis
    float floc_size = 3;             ///< mm: the scale of the cloudy formation
    float floc_strength = 0.5f;      ///< 0 even .. 1 fibres only in the flocs
    // Fines (the pinning texture)
    float fines_density = 2;         ///< fragments per mm^2
    float fines_length = 0.4f;       ///< mm
    // Sizing (the alum texture)
    float alum_density = 1;          ///< dots per mm^2
    float alum_size = 0.15f;         ///< dot radius, mm
    // Surface (the relief)
    float felt_size = 0;             ///< mm; 0: no felt, the relief is the fibre density
    float felt_strength = 0;         ///< 0 .. 1: the felt's share of the relief

    float sites_per_mm() const { return dpi / 25.4f; }
};

/// Grain G, alum A, pinning P and relief, each width x height in [0, 1].
struct PaperTextures {
    Plane grain, alum, pinning, relief;
};

PaperTextures generate_paper(int width, int height, std::uint64_t seed, const PaperRecipe& recipe);

/// A fibre's centre line as generate_paper draws it into the grain: points a quarter
/// site apart, in sites, and what each adds to the grain (its width there: the fibre
/// tapers over its ends).
struct FibrePath {
    std::vector<float> x, y, weight;
};
/// The first `count` fibres of the grain generate_paper makes (fewer on a small
/// canvas), for measuring their shapes (curl index, widths).
std::vector<FibrePath> sample_fibres(int width, int height, std::uint64_t seed, const PaperRecipe& recipe, int count);

}  // namespace inkplay::sim

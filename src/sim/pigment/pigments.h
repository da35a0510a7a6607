#pragma once
/// \file pigments.h
/// The pigment library (docs/pigments.md): each pigment's Kubelka-Munk absorption K and
/// scattering S per R, G, B channel (per unit of deposited amount, kubelka_munk.h),
/// and how it behaves in the water: density (how fast it settles), staining (how much
/// of it fixes for good) and granularity (how much it collects in the paper's valleys).
/// Curtis et al. 1997 publish twelve (their Figure 5); a config file adds more.

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace inkplay::sim {

struct Pigment {
    std::string name;          ///< kebab-case, e.g. "french-ultramarine"
    std::array<float, 3> k{};  ///< absorption per channel
    std::array<float, 3> s{};  ///< scattering per channel
    float density = 0.f;       ///< Curtis' rho
    float staining = 1.f;      ///< Curtis' omega
    float granularity = 0.f;   ///< Curtis' gamma
};

/// Curtis et al. 1997's twelve pigments under kebab-case names, then InkPlay's three
/// dyes (dye-cyan, dye-magenta, dye-yellow: one channel each, no scattering).
const std::vector<Pigment>& published_pigments();

/// "French Ultramarine", "french_ultramarine" -> "french-ultramarine".
std::string pigment_key(std::string_view name);

/// The pigment called `name` in `extra` (a config's own, which win) or the published
/// ones; nullptr if none.
const Pigment* find_pigment(std::string_view name, const std::vector<Pigment>& extra = {});

/// What is wrong with a pigment's values (negative K or S, nothing absorbed or
/// scattered at all, granularity outside [0, 1] ...), or "" if nothing.
std::string pigment_problem(const Pigment& p);

}  // namespace inkplay::sim

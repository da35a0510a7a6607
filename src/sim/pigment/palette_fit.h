#pragma once
/// \file palette_fit.h
/// Which amounts of a palette's pigments show a colour (docs/pigments.md): a frame's
/// colour is split into its palette per pixel, so that the ink the model carries is
/// pigment, rendered by Kubelka-Munk over the paper (kubelka_munk.h).

#include "sim/pigment/pigments.h"

#include <array>
#include <memory>
#include <vector>

namespace inkplay::sim {

struct Palette {
    std::vector<Pigment> pigments;         ///< 1 to kMaxPigments
    std::array<float, 3> paper{1.f, 1.f, 1.f};  ///< the paper's reflectance (linear)
    static constexpr int kMaxPigments = 8;
};

/// The most of one pigment a fitted colour holds: two units (one unit of a dye passes 2 %
/// of its channel twice, two units 0.04 %: darker than an 8-bit step of the paper).
inline constexpr float kMaxFitAmount = 2.f;

/// The reflectance of a layer holding `amounts` of each pigment (one unit of amount is
/// one unit of Curtis' layer thickness), lying on the paper.
std::array<float, 3> palette_colour(const Palette& palette, const float* amounts);

/// The amounts (>= 0, one per pigment) whose layer shows `rgb` (linear reflectance in
/// [0, 1], over the paper): a non-negative least-squares fit in Kubelka-Munk's
/// absorption space, -ln(R / paper) / 2 = sum of amount x K (exact for pigments that
/// do not scatter), then two Gauss-Newton steps on the layer's real reflectance, each
/// a non-negative least-squares problem again. A colour the palette cannot show gets
/// the nearest it can, with no pigment's amount above kMaxFitAmount (all scaled down
/// together, keeping the mix, where the fit wanted more).
void fit_colour(const Palette& palette, const std::array<float, 3>& rgb, float* amounts);

/// fit_colour tabulated over the colour cube, for the millions of pixels of a frame:
/// kNodes per channel, spaced evenly in sqrt(colour) (dark colours need the finer
/// steps), read trilinearly. Deterministic: the same amounts on every machine.
class PaletteTable {
  public:
    explicit PaletteTable(const Palette& palette);
    int pigments() const { return m_pigments; }
    /// The amounts for a colour (each channel clamped to [0, 1]).
    void amounts(const std::array<float, 3>& rgb, float* out) const;
    static constexpr int kNodes = 33;

  private:
    int m_pigments;
    std::vector<float> m_amounts;  ///< node (r, g, b) -> m_pigments values
};

/// Non-negative least squares (Lawson and Hanson 1974): x >= 0 minimising
/// |A x - b|^2 for a 3 x n matrix A (column j = A[j]), n <= Palette::kMaxPigments.
void nnls3(const std::array<float, 3>* columns, int n, const std::array<float, 3>& b, float* x);

}  // namespace inkplay::sim

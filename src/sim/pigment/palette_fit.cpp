#include "sim/pigment/palette_fit.h"

#include "sim/exp_log.h"
#include "sim/pigment/kubelka_munk.h"

#include "image/parallel.h"

#include <algorithm>
#include <cmath>

namespace inkplay::sim {

using image::parallel_for_index;

namespace {

/// Solves the normal equations of A restricted to the columns in `passive` (Cholesky
/// with a tiny ridge: columns that are nearly parallel still give an answer).
void solve_passive(const std::array<float, 3>* a, int n, const bool* passive, const std::array<float, 3>& b,
                   double* z)
{
    int idx[Palette::kMaxPigments], m = 0;
    for (int j = 0; j < n; ++j)
        if (passive[j])
            idx[m++] = j;
    double g[Palette::kMaxPigments][Palette::kMaxPigments], r[Palette::kMaxPigments];
    for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) {
            double sum = 0;
            for (int c = 0; c < 3; ++c)
                sum += double(a[idx[i]][c]) * a[idx[j]][c];
            g[i][j] = sum;
        }
        g[i][i] += 1e-9;
        double sum = 0;
        for (int c = 0; c < 3; ++c)
            sum += double(a[idx[i]][c]) * b[c];
        r[i] = sum;
    }
    // Cholesky G = L L^T in place, then the two triangular solves.
    for (int i = 0; i < m; ++i) {
        for (int k = 0; k < i; ++k)
            g[i][i] -= g[i][k] * g[i][k];
        g[i][i] = std::sqrt(std::max(g[i][i], 1e-300));
        for (int j = i + 1; j < m; ++j) {
            for (int k = 0; k < i; ++k)
                g[j][i] -= g[j][k] * g[i][k];
            g[j][i] /= g[i][i];
        }
    }
    for (int i = 0; i < m; ++i) {
        for (int k = 0; k < i; ++k)
            r[i] -= g[i][k] * r[k];
        r[i] /= g[i][i];
    }
    for (int i = m - 1; i >= 0; --i) {
        for (int k = i + 1; k < m; ++k)
            r[i] -= g[k][i] * r[k];
        r[i] /= g[i][i];
    }
    for (int j = 0; j < n; ++j)
        z[j] = 0;
    for (int i = 0; i < m; ++i)
        z[idx[i]] = r[i];
}

km::Layer mixed_layer(const Palette& palette, const float* amounts, int c)
{
    float k = 0.f, s = 0.f;
    for (size_t i = 0; i < palette.pigments.size(); ++i) {
        k += amounts[i] * palette.pigments[i].k[c];
        s += amounts[i] * palette.pigments[i].s[c];
    }
    return km::layer(k, s, 1.f);
}

}  // namespace

void nnls3(const std::array<float, 3>* a, int n, const std::array<float, 3>& b, float* x)
{
    bool passive[Palette::kMaxPigments] = {};
    double xd[Palette::kMaxPigments] = {}, z[Palette::kMaxPigments];
    for (int iteration = 0; iteration < 3 * Palette::kMaxPigments; ++iteration) {
        // The gradient's descent direction w = A^T (b - A x); the most promising
        // active column joins the passive set.
        double residual[3];
        for (int c = 0; c < 3; ++c) {
            double sum = b[c];
            for (int j = 0; j < n; ++j)
                sum -= a[j][c] * xd[j];
            residual[c] = sum;
        }
        int best = -1;
        double best_w = 1e-12;
        for (int j = 0; j < n; ++j) {
            if (passive[j])
                continue;
            const double w = a[j][0] * residual[0] + a[j][1] * residual[1] + a[j][2] * residual[2];
            if (w > best_w)
                best_w = w, best = j;
        }
        if (best < 0)
            break;
        passive[best] = true;
        // Solve on the passive set; step back toward x while that leaves a column < 0.
        for (int inner = 0; inner < 3 * Palette::kMaxPigments; ++inner) {
            solve_passive(a, n, passive, b, z);
            double alpha = 1;
            bool clipped = false;
            for (int j = 0; j < n; ++j)
                if (passive[j] && z[j] <= 0) {
                    const double t = xd[j] / (xd[j] - z[j]);
                    if (t < alpha)
                        alpha = t;
                    clipped = true;
                }
            if (!clipped) {
                std::copy(z, z + n, xd);
                break;
            }
            for (int j = 0; j < n; ++j) {
                if (!passive[j])
                    continue;
                xd[j] += alpha * (z[j] - xd[j]);
                if (xd[j] <= 1e-12)
                    xd[j] = 0, passive[j] = false;
            }
        }
    }
    for (int j = 0; j < n; ++j)
        x[j] = float(std::max(xd[j], 0.0));
}

std::array<float, 3> palette_colour(const Palette& palette, const float* amounts)
{
    std::array<float, 3> rgb;
    for (int c = 0; c < 3; ++c)
        rgb[c] = km::over(mixed_layer(palette, amounts, c), palette.paper[c]);
    return rgb;
}

void fit_colour(const Palette& palette, const std::array<float, 3>& rgb, float* amounts)
{
    const int n = int(palette.pigments.size());
    std::array<float, 3> columns[Palette::kMaxPigments], target;
    // Absorption space: a layer that does not scatter shows paper x e^(-2 K x).
    for (int j = 0; j < n; ++j)
        columns[j] = palette.pigments[size_t(j)].k;
    for (int c = 0; c < 3; ++c) {
        const float r = std::clamp(rgb[c] / palette.paper[c], 1e-3f, 1.f);
        target[c] = -0.5f * 0.6931472f * log2_exact_everywhere(r);  // (libm's log may differ by machine)
    }
    nnls3(columns, n, target, amounts);
    // Gauss-Newton on the reflectance itself: J (x' - x) = rgb - R(x), x' >= 0, i.e.
    // J x' = rgb - R(x) + J x, with J by forward differences. A step that does not
    // bring the colour closer is halved (up to four times), else the fit stops: the
    // result is never further from the colour than the absorption fit.
    auto distance = [&](const float* x) {
        const std::array<float, 3> shown = palette_colour(palette, x);
        float d = 0.f;
        for (int c = 0; c < 3; ++c)
            d += (shown[c] - rgb[c]) * (shown[c] - rgb[c]);
        return d;
    };
    float now = distance(amounts);
    for (int step = 0; step < 8 && now > 1e-10f; ++step) {
        const std::array<float, 3> at = palette_colour(palette, amounts);
        std::array<float, 3> rhs;
        for (int c = 0; c < 3; ++c)
            rhs[c] = rgb[c] - at[c];
        for (int j = 0; j < n; ++j) {
            float moved[Palette::kMaxPigments];
            std::copy(amounts, amounts + n, moved);
            const float h = 1e-3f * std::max(amounts[j], 1.f);
            moved[j] += h;
            const std::array<float, 3> there = palette_colour(palette, moved);
            for (int c = 0; c < 3; ++c) {
                columns[j][c] = (there[c] - at[c]) / h;
                rhs[c] += columns[j][c] * amounts[j];
            }
        }
        float next[Palette::kMaxPigments];
        nnls3(columns, n, rhs, next);
        float d = distance(next);
        for (int halving = 0; halving < 4 && !(d < now); ++halving) {
            for (int j = 0; j < n; ++j)
                next[j] = 0.5f * (next[j] + amounts[j]);
            d = distance(next);
        }
        if (!(d < now))
            break;
        std::copy(next, next + n, amounts);
        now = d;
    }
    // A colour darker than the palette's mixes can show draws the fit to ever more
    // pigment (an Indian red and cerulean palette fitted black as 4.8 and 8 units): past
    // kMaxFitAmount a pigment darkens nothing an 8-bit step would show, and so much
    // pigment would flood the paper. The amounts are scaled down together (the mix's
    // hue kept) so that none exceeds it.
    float most = 0.f;
    for (int j = 0; j < n; ++j)
        most = std::max(most, amounts[j]);
    if (most > kMaxFitAmount)
        for (int j = 0; j < n; ++j)
            amounts[j] *= kMaxFitAmount / most;
}

PaletteTable::PaletteTable(const Palette& palette) : m_pigments(int(palette.pigments.size()))
{
    constexpr int n = kNodes;
    m_amounts.resize(size_t(n * n * n * m_pigments));
    parallel_for_index(size_t(n), [&](size_t r) {
        for (int g = 0; g < n; ++g)
            for (int b = 0; b < n; ++b) {
                auto colour = [](int i) { const float v = float(i) / float(kNodes - 1); return v * v; };
                fit_colour(palette, {colour(int(r)), colour(g), colour(b)},
                           &m_amounts[size_t(((int(r) * n + g) * n + b) * m_pigments)]);
            }
    });
}

void PaletteTable::amounts(const std::array<float, 3>& rgb, float* out) const
{
    constexpr int n = kNodes;
    int lo[3];
    float f[3];
    for (int c = 0; c < 3; ++c) {
        const float v = std::sqrt(std::clamp(rgb[size_t(c)], 0.f, 1.f)) * float(n - 1);
        lo[c] = std::min(int(v), n - 2);
        f[c] = v - float(lo[c]);
    }
    for (int p = 0; p < m_pigments; ++p)
        out[p] = 0.f;
    for (int corner = 0; corner < 8; ++corner) {
        float w = 1.f;
        int node = 0;
        for (int c = 0; c < 3; ++c) {
            const int up = (corner >> (2 - c)) & 1;
            w *= up ? f[c] : 1.f - f[c];
            node = node * n + lo[c] + up;
        }
        const float* a = &m_amounts[size_t(node * m_pigments)];
        for (int p = 0; p < m_pigments; ++p)
            out[p] += w * a[p];
    }
}

}  // namespace inkplay::sim

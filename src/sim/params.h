#pragma once
/// \file params.h
/// The model parameters the kernels read, in lattice units. The defaults, ranges and
/// reasons live in the one parameter table (config/param_table.cpp); this struct only
/// carries the resolved values into sim/, which knows no config files.

#include "sim/planes.h"

#include <algorithm>
#include <memory>
#include <optional>
#include <vector>

namespace inkplay::sim {

/// Art direction (docs/art-direction.md): the parameters the model takes per site,
/// each a plane of its value where a shot directs it (a map, per-object values), else
/// empty. Only what a shot directs is allocated and read.
struct SitePlanes {
    std::optional<Plane> lambda, epsilon_s, epsilon_b;
    std::optional<Plane> eta, mu, xi;  ///< the fixture's rates (MoXi)
    std::optional<Plane> omega;        ///< the relaxation, within its stable range (0, 2)
    std::optional<Plane> k[5];         ///< the blocking weights k1 .. k5 (thesis eq. 10)
    std::optional<Plane> q1;           ///< the pinning threshold's base (thesis eq. 13)
    std::optional<Plane> gamma, varsigma;  ///< MoXi's hindrance
    bool hindrance_directed() const { return gamma || varsigma; }
    bool blocking_directed() const { return k[0] || k[1] || k[2] || k[3] || k[4] || q1; }
    bool empty() const
    {
        return !lambda && !epsilon_s && !epsilon_b && !eta && !mu && !xi && !omega && !blocking_directed() &&
               !hindrance_directed();
    }
    /// Where some of blocking's are directed, one row of each of the others' values:
    /// the directed kernel reads every one of them per site, the undirected ones from
    /// this row (in the cache) instead of a plane (made by direct()).
    std::vector<float> blocking_rows;
    std::vector<float> hindrance_rows;  ///< the same for gamma, varsigma
};

struct InkParams {
    // Flow (thesis eq. 1-4, 11-12)
    float omega = 0;       ///< LBGK relaxation; viscosity nu = (1/omega - 1/2)/3
    float rho0 = 0;        ///< reference density of the incompressible LBE
    float alpha = 0;       ///< psi = smoothstep(0, alpha, rho)
    float speed_scale = 0; ///< thesis 5.1: stored velocity = speed_scale * lattice velocity
    // Surface and seeping (thesis eq. 7-8, 4.3.1)
    float pi = 0;          ///< fibre capacity
    float lambda = 0;      ///< receptivity max(1 - rho/lambda, base_mask)
    float base_mask = 0;
    float initial_velocity[2] = {0, 0}; ///< imposed on deposited sites (scaled units)
    // Blocking and pinning (thesis eq. 9, 10, 13)
    float k[5] = {0, 0, 0, 0, 0};       ///< kappa = k1 + k2 G + k3 A + k4 g + k5 h
    float pinning_kappa = 0;
    float q[3] = {0, 0, 0};             ///< sigma = q1 + q2 h + q3 lerp(G, P, ...)
    float theta = 0;
    // Evaporation
    float epsilon_s = 0;   ///< surface evaporation per step from each wet site
    float epsilon_b = 0;   ///< more per step where a site's sides face dry paper
    float epsilon_relief = 0;  ///< how much the relief varies epsilon_s: x (1 + epsilon_relief (2 relief - 1))
    // Pigment advection (thesis eq. 14-15, MoXi hindrance)
    float pf_back_distribution = 0;
    float gamma = 0;
    float varsigma = 0;
    // Fixture (MoXi)
    float eta = 0;
    float mu = 0;
    float xi = 0;
    // MoXi's boundary trimming (render only)
    bool boundary_trimming = false;
    float trim_scale = 0;  ///< rscale
    float trim_bias = 0;   ///< rbias
    // Per site where directed (SitePlanes; null: the value above everywhere), kept
    // alive by `site`.
    const Plane* lambda_at = nullptr;
    const Plane* epsilon_s_at = nullptr;
    const Plane* epsilon_b_at = nullptr;
    const Plane* eta_at = nullptr;
    const Plane* mu_at = nullptr;
    const Plane* xi_at = nullptr;
    const Plane* omega_at = nullptr;
    const Plane* k_at[5] = {nullptr, nullptr, nullptr, nullptr, nullptr};
    const Plane* q1_at = nullptr;
    const float* blocking_rows = nullptr;  ///< SitePlanes::blocking_rows: k1 .. k5, q1
    const Plane* gamma_at = nullptr;
    const Plane* varsigma_at = nullptr;
    const float* hindrance_rows = nullptr;  ///< SitePlanes::hindrance_rows: gamma, varsigma
    std::shared_ptr<const SitePlanes> site;
};

/// `p` with `planes` as its per-site values (an empty SitePlanes: none).
inline void direct(InkParams& p, SitePlanes planes)
{
    if (planes.blocking_directed()) {
        int width = 0;
        for (const auto* d : {&planes.k[0], &planes.k[1], &planes.k[2], &planes.k[3], &planes.k[4], &planes.q1})
            if (*d)
                width = (*d)->width();
        planes.blocking_rows.assign(6 * size_t(width), 0.f);
        for (int i = 0; i < 6; ++i)
            std::fill(planes.blocking_rows.begin() + long(i) * width, planes.blocking_rows.begin() + long(i + 1) * width,
                      i < 5 ? p.k[i] : p.q[0]);
    }
    if (planes.hindrance_directed()) {
        const int width = (planes.gamma ? *planes.gamma : *planes.varsigma).width();
        planes.hindrance_rows.assign(2 * size_t(width), p.gamma);
        std::fill(planes.hindrance_rows.begin() + width, planes.hindrance_rows.end(), p.varsigma);
    }
    auto owner = std::make_shared<const SitePlanes>(std::move(planes));
    p.lambda_at = owner->lambda ? &*owner->lambda : nullptr;
    p.epsilon_s_at = owner->epsilon_s ? &*owner->epsilon_s : nullptr;
    p.epsilon_b_at = owner->epsilon_b ? &*owner->epsilon_b : nullptr;
    p.eta_at = owner->eta ? &*owner->eta : nullptr;
    p.mu_at = owner->mu ? &*owner->mu : nullptr;
    p.xi_at = owner->xi ? &*owner->xi : nullptr;
    p.omega_at = owner->omega ? &*owner->omega : nullptr;
    for (int i = 0; i < 5; ++i)
        p.k_at[i] = owner->k[i] ? &*owner->k[i] : nullptr;
    p.q1_at = owner->q1 ? &*owner->q1 : nullptr;
    p.blocking_rows = owner->blocking_rows.empty() ? nullptr : owner->blocking_rows.data();
    p.gamma_at = owner->gamma ? &*owner->gamma : nullptr;
    p.varsigma_at = owner->varsigma ? &*owner->varsigma : nullptr;
    p.hindrance_rows = owner->hindrance_rows.empty() ? nullptr : owner->hindrance_rows.data();
    p.site = owner->empty() ? nullptr : std::move(owner);
}

/// Row y of a directed parameter's plane, or null where the shot gives one value.
inline const float* site_row(const Plane* plane, int y) { return plane ? plane->row(y) : nullptr; }

}  // namespace inkplay::sim

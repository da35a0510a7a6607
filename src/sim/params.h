#pragma once
/// \file params.h
/// The model parameters the kernels read, in lattice units. The defaults, ranges and
/// reasons live in the one parameter table (config/param_table.cpp); this struct only
/// carries the resolved values into sim/, which knows no config files.

#include "sim/planes.h"

#include <memory>

namespace inkplay::sim {

struct Palette;

struct SitePlanes;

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
    float edge_band = 1;   ///< the width (a Gaussian's sigma, sites) of the band epsilon_b acts on (edge_band.h)
    float epsilon_relief = 0;  ///< how much the relief varies epsilon_s: x (1 + epsilon_relief (2 relief - 1))
    // Pigment advection (thesis eq. 14-15, MoXi hindrance)
    float pf_back_distribution = 0;
    float gamma = 0;
    float pigment_diffusion = 0;  ///< sites^2 per step (transport.h)
    float varsigma = 0;
    // Fixture (MoXi)
    float eta = 0;
    float mu = 0;
    float xi = 0;
    float fibre_fixture = 0;  ///< 0 .. 1: how much slower pigment settles between the fibres than on them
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
    const Plane* speed_scale_at = nullptr;
    float speed_scale_most = 0;  ///< the largest of speed_scale_at (how far advection can reach)
    std::shared_ptr<const SitePlanes> site;
    /// The palette the ink is rendered by (Kubelka-Munk, palette_fit.h), one pigment per
    /// carried pigment channel; null: each channel is one ink, thesis eq. 6.
    std::shared_ptr<const Palette> palette;
    float pigment_rate = 0;  ///< scales the palette's settling and lifting (pigment_exchange)
    float lift_share = 0;    ///< a dried wash's share that water wetting it again lifts, x 1/staining
};

/// Row y of a directed parameter's plane, or null where the shot gives one value.
inline const float* site_row(const Plane* plane, int y) { return plane ? plane->row(y) : nullptr; }

}  // namespace inkplay::sim

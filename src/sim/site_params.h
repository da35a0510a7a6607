#pragma once
/// \file site_params.h
/// Art direction (docs/art-direction.md): the parameters the model takes per site,
/// each a plane of its value where a shot directs it (a map, per-object values), else
/// empty. Only what a shot directs is allocated and read; the kernels read them
/// through InkParams' `*_at` pointers (null: the shot's value everywhere).

#include "sim/params.h"

#include <array>
#include <optional>
#include <vector>

namespace inkplay::sim {

struct SitePlanes {
    std::optional<Plane> lambda, epsilon_s, epsilon_b;
    std::optional<Plane> eta, mu, xi;      ///< the fixture's rates (MoXi)
    std::optional<Plane> omega;            ///< the relaxation, within its stable range (0, 2)
    std::optional<Plane> k[5];             ///< the blocking weights k1 .. k5 (thesis eq. 10)
    std::optional<Plane> q1;               ///< the pinning threshold's base (thesis eq. 13)
    std::optional<Plane> gamma, varsigma;  ///< MoXi's hindrance
    std::optional<Plane> speed_scale;      ///< thesis 5.1's speedScale
    bool hindrance_directed() const { return gamma || varsigma; }
    bool blocking_directed() const { return k[0] || k[1] || k[2] || k[3] || k[4] || q1; }
    bool empty() const;
    /// Where some of blocking's (hindrance's) are directed, one row of each of the
    /// others' values: the directed kernel reads every one of them per site, the
    /// undirected ones from this row (in the cache) instead of a plane (direct()).
    std::vector<float> blocking_rows;  ///< k1 .. k5, q1
    std::vector<float> hindrance_rows; ///< gamma, varsigma
};

/// One parameter SitePlanes holds: its name in the parameter table, its plane there,
/// where InkParams points at it, and its value in InkParams.
struct SiteParam {
    const char* name;
    std::optional<Plane>& (*plane)(SitePlanes&);
    const Plane*& (*at)(InkParams&);
    float (*value)(const InkParams&);
};
/// Every one, in the order the direction AOV lists them.
const std::array<SiteParam, 16>& site_params();

/// `p` with `planes` as its per-site values (an empty SitePlanes: none).
void direct(InkParams& p, SitePlanes planes);

}  // namespace inkplay::sim

#include "sim/site_params.h"

#include <algorithm>

namespace inkplay::sim {

// (each entry's lambdas: the member of SitePlanes, of InkParams' pointers, of its values)
#define INKPLAY_SITE_PARAM(name, member, at_member, value_member)                                                  \
    SiteParam                                                                                                       \
    {                                                                                                               \
        name, [](SitePlanes& s) -> std::optional<Plane>& { return s.member; },                                     \
            [](InkParams& p) -> const Plane*& { return p.at_member; },                                              \
            [](const InkParams& p) { return p.value_member; }                                                       \
    }

const std::array<SiteParam, 16>& site_params()
{
    static const std::array<SiteParam, 16> table = {
        INKPLAY_SITE_PARAM("lambda", lambda, lambda_at, lambda),
        INKPLAY_SITE_PARAM("epsilonS", epsilon_s, epsilon_s_at, epsilon_s),
        INKPLAY_SITE_PARAM("epsilonB", epsilon_b, epsilon_b_at, epsilon_b),
        INKPLAY_SITE_PARAM("eta", eta, eta_at, eta),
        INKPLAY_SITE_PARAM("mu", mu, mu_at, mu),
        INKPLAY_SITE_PARAM("xi", xi, xi_at, xi),
        INKPLAY_SITE_PARAM("omega", omega, omega_at, omega),
        INKPLAY_SITE_PARAM("k1", k[0], k_at[0], k[0]),
        INKPLAY_SITE_PARAM("k2", k[1], k_at[1], k[1]),
        INKPLAY_SITE_PARAM("k3", k[2], k_at[2], k[2]),
        INKPLAY_SITE_PARAM("k4", k[3], k_at[3], k[3]),
        INKPLAY_SITE_PARAM("k5", k[4], k_at[4], k[4]),
        INKPLAY_SITE_PARAM("q1", q1, q1_at, q[0]),
        INKPLAY_SITE_PARAM("gamma", gamma, gamma_at, gamma),
        INKPLAY_SITE_PARAM("varsigma", varsigma, varsigma_at, varsigma),
        INKPLAY_SITE_PARAM("speedScale", speed_scale, speed_scale_at, speed_scale),
    };
    return table;
}
#undef INKPLAY_SITE_PARAM

bool SitePlanes::empty() const
{
    auto& self = const_cast<SitePlanes&>(*this);  // (the table's accessors are for both)
    return std::none_of(site_params().begin(), site_params().end(),
                        [&](const SiteParam& s) { return bool(s.plane(self)); });
}

namespace {

/// One row of each value of `group` (its members' indices in site_params()), where
/// any of them is directed.
std::vector<float> value_rows(SitePlanes& planes, const InkParams& p, std::initializer_list<int> group)
{
    int width = 0;
    for (int i : group)
        if (const auto& plane = site_params()[size_t(i)].plane(planes))
            width = plane->width();
    std::vector<float> rows;
    if (width == 0)
        return rows;
    for (int i : group)
        rows.insert(rows.end(), size_t(width), site_params()[size_t(i)].value(p));
    return rows;
}

}  // namespace

void direct(InkParams& p, SitePlanes planes)
{
    planes.blocking_rows = value_rows(planes, p, {7, 8, 9, 10, 11, 12});  // k1 .. k5, q1
    planes.hindrance_rows = value_rows(planes, p, {13, 14});             // gamma, varsigma
    auto owner = std::make_shared<SitePlanes>(std::move(planes));
    for (const SiteParam& s : site_params()) {
        auto& plane = s.plane(*owner);
        s.at(p) = plane ? &*plane : nullptr;
    }
    p.blocking_rows = owner->blocking_rows.empty() ? nullptr : owner->blocking_rows.data();
    p.hindrance_rows = owner->hindrance_rows.empty() ? nullptr : owner->hindrance_rows.data();
    p.speed_scale_most = 0;
    if (owner->speed_scale)  // (advection sizes its reach by it: in place or with a second buffer)
        for (int y = 0; y < owner->speed_scale->height(); ++y)
            for (int x = 0; x < owner->speed_scale->width(); ++x)
                p.speed_scale_most = std::max(p.speed_scale_most, owner->speed_scale->at(x, y));
    p.site = owner->empty() ? nullptr : std::shared_ptr<const SitePlanes>(std::move(owner));
}

}  // namespace inkplay::sim

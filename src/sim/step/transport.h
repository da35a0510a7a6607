#pragma once
/// \file transport.h
/// Pigment transport and the fixture (docs/model.md steps 7-8, "Conservative
/// transport"): every constituent moves with the water that crossed each lattice
/// link in this step's streaming, so what leaves a site arrives at its neighbour and
/// the total of every constituent is conserved (a finite-volume, donor-cell form).
///
/// Streaming records, per link, the net water that crossed it (LinkFlux). A site's
/// pigment amount is its concentration times its water; a link carries
///     (net water across it) x (the donor's share) x (the donor's concentration),
/// the donor being the site the water left. The share is MoXi's hindrance, 1 - gamma*
/// (pigment lags slow water: the light fringe), limited so that no site sends more
/// pigment than it holds (so amounts stay non-negative). Uniform ink stays uniform:
/// the amounts move exactly as the water does. Evaporation takes water and leaves the
/// pigment, so where it is fastest, at the pinned contact line, the water that flows
/// outwards to replace it carries pigment there: the darkened rim (Deegan et al.
/// 1997; Curtis et al. 1997 section 4.3).
///
/// Both the plain and the fast step run these functions: the same bits.

#include "sim/step/link_flux.h"
#include "sim/params.h"
#include "sim/step/phases.h"
#include "sim/state.h"

namespace inkplay::sim {

/// Pass 1 of the transport: `share` of the tile's sites (MoXi's 1 - gamma*, limited
/// so that a site sends at most the pigment it holds).
void pigment_share(const State& st, const InkParams& p, TransportScratch& t, Tile tile);
/// Pass 2: the pigment amounts after transport, then the fixture (MoXi's procedure
/// on amounts: F of the pigment in play settles, the rest stays suspended in the
/// water left; all of it once the site is dry), a palette's exchange, rho_trim. The new
/// concentrations go to `pf_out` (read from st.pf: neighbours need the old values);
/// px, h, under, dried and rho_trim are updated in place (own sites only).
void transport_and_settle(State& st, const InkParams& p, const TransportScratch& t, std::vector<Plane>& pf_out,
                          Tile tile);

}  // namespace inkplay::sim

#pragma once
/// \file lag.h
/// Moving shots by whole sites (docs/model.md, "Moving shots"): where a frame's motion
/// is one translation (a camera pan over still content), the carry moves the state by
/// whole sites, exact copies that neither blur nor lose anything, and keeps the
/// fraction of a site it did not move as the state's lag behind the screen
/// (Carried::lag). Site (x, y) then holds what the screen shows at (x, y) + lag: the
/// frame a shot deposits is sampled at the sites' screen positions before it lands, and
/// what it renders is sampled back to the screen's pixels, each once a frame, so no
/// blur accumulates however long the pan.

#include "sim/follow/carry_rules.h"
#include "sim/planes.h"
#include "sim/state.h"

#include <vector>

namespace inkplay::sim {

/// Before a carry: where `carry` is a translation (every site that carries something
/// moves alike, to kSameMotion), its offsets become the whole sites that keep the lag
/// within half a site, and the lag what is left; elsewhere the lag goes back to 0 (the
/// offsets take it in: a bilinear carry as before). The camera's map is turned into the
/// sites' (Carried::world maps sites to paper). With no lag before and no translation
/// the carry is left as it is, bit for bit. The paper on the screen (PaperFollow
/// screen) keeps no lag. Where it changes the offsets it keeps the motion as the
/// vectors gave it in Carried::moved_x, moved_y (what the frame's deposit and --aov
/// motion read) and returns true.
bool move_by_whole_sites(Carried& carried, Carry& carry, const CarryRules& rules);

/// The motions of two sites that count as one translation: a thousandth of a site.
inline constexpr float kSameMotion = 1e-3f;

/// Each plane (the canvas' size) sampled at the sites' screen positions: what the
/// screen shows at (x, y) + lag (image/subsite_shift.h: a limited Catmull-Rom, the
/// edge's value past it). A lag of 0 changes nothing.
void screen_to_sites(const Carried& carried, const std::vector<Plane*>& planes);
/// The reverse: each plane (the state's sites) sampled at the screen's pixels.
void sites_to_screen(const Carried& carried, const std::vector<Plane*>& planes);
/// The same for one plane, into a new one.
Plane on_screen(const Carried& carried, const Plane& sites);

} // namespace inkplay::sim

#include "sim/state.h"

namespace inkplay::sim {

State::State(int width, int height, Channels ch) : channels(ch)
{
    auto planes = [&](std::vector<Plane>& v) {
        v.clear();
        for (int c = 0; c < ch.count(); ++c)
            v.emplace_back(width, height);
    };
    s.reset(width, height);
    planes(ps);
    for (auto& fi : f)
        fi.reset(width, height);
    rho.reset(width, height);
    ux.reset(width, height);
    uy.reset(width, height);
    planes(pf);
    rho_prev.reset(width, height);
    rho_trim.reset(width, height);
    rho_trim.fill(kNeverWet);
    planes(px);
    h.reset(width, height);
    grain.reset(width, height);
    grain.fill(1.f);  // blank (white) paper until a texture is given (thesis 4.4.3)
    alum.reset(width, height);
    pinning.reset(width, height);
    kappa.reset(width, height);
    pinned.reset(width, height);
    deposited.reset(width, height);
}

size_t State::bytes_per_site(Channels ch)
{
    const size_t floats = 1 /*s*/ + ch.count() /*ps*/ + d2q9::q /*f*/ + 3 /*rho,u*/
                          + ch.count() /*pf*/ + 2 /*rho_prev, rho_trim*/ + ch.count() /*px*/
                          + 1 /*h*/ + 3 /*paper*/ + 1 /*kappa*/;
    return floats * sizeof(float) + 2 /*masks*/;
}

}  // namespace inkplay::sim

#include "sim/state.h"

#include "sim/planes.h"

#include <functional>
#include <string>
#include <vector>

namespace inkplay::sim {

State::State(int width, int height, Channels ch) : channels(ch)
{
    ps.resize(ch.count());
    pf.resize(ch.count());
    px.resize(ch.count());
    // Every plane allocated, then filled a plane per task on the worker threads: on a
    // large canvas the first touch of the pages (the kernel zeroing each one it maps)
    // is most of the start-up, and so it runs on every core.
    std::vector<std::function<void()>> fills;
    for_each_plane(*this, [&](const std::string&, Plane& plane) {
        plane.allocate(width, height);
        // Blank (white) paper until a texture is given (thesis 4.4.3); never-wet sites.
        const float value = &plane == &grain ? 1.f : &plane == &rho_trim ? kNeverWet : 0.f;
        fills.push_back([&plane, value] {
            plane.zero();
            if (value != 0.f)
                plane.fill(value);
        });
    });
    for_each_mask(*this, [&](const std::string&, MaskPlane& mask) {
        mask.allocate(width, height);
        fills.push_back([&mask] { mask.zero(); });
    });
    parallel_for_index(fills.size(), [&](size_t i) { fills[i](); });
}

void State::layer_washes()
{
    under.resize(size_t(channels.pigments));
    for (Plane& p : under) {
        p.allocate(width(), height());
        p.zero();
    }
    dried.allocate(width(), height());
    dried.zero();
}

void State::carry_along()
{
    Carried c;
    for (Plane* p : {&c.coverage, &c.paper_x, &c.paper_y, &c.next_x, &c.next_y, &c.fade, &c.moved_x, &c.moved_y})
        p->allocate(width(), height());
    parallel_for_index(size_t(height()), [&](size_t yi) {
        const int y = int(yi);
        for (int x = 0; x < width(); ++x) {
            c.coverage.at(x, y) = c.fade.at(x, y) = c.moved_x.at(x, y) = c.moved_y.at(x, y) = 0.f;
            c.paper_x.at(x, y) = c.next_x.at(x, y) = float(x);
            c.paper_y.at(x, y) = c.next_y.at(x, y) = float(y);
        }
    });
    c.source = {grain, alum, pinning, relief};  // copies
    carried = std::move(c);
}

Affine Affine::after(const Affine& first) const
{
    const double* a = m;
    const double* b = first.m;
    Affine out;
    out.m[0] = a[0] + a[1] * b[0] + a[2] * b[3];
    out.m[1] = a[1] * b[1] + a[2] * b[4];
    out.m[2] = a[1] * b[2] + a[2] * b[5];
    out.m[3] = a[3] + a[4] * b[0] + a[5] * b[3];
    out.m[4] = a[4] * b[1] + a[5] * b[4];
    out.m[5] = a[4] * b[2] + a[5] * b[5];
    return out;
}

size_t State::bytes_per_site(Channels ch, bool carried)
{
    State layout;  // (no planes allocated: only counted)
    layout.channels = ch;
    if (carried)
        layout.carried.emplace();
    layout.ps.resize(ch.count());
    layout.pf.resize(ch.count());
    layout.px.resize(ch.count());
    size_t bytes = 0;
    for_each_plane(layout, [&](const std::string&, const Plane&) { bytes += sizeof(float); });
    for_each_mask(layout, [&](const std::string&, const MaskPlane&) { bytes += sizeof(std::uint8_t); });
    return bytes;
}

}  // namespace inkplay::sim

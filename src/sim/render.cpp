#include "sim/render.h"

#include "common/error.h"
#include "sim/math.h"

#include "sim/parallel.h"

namespace inkplay::sim {

Rendered render(const State& st, const InkParams& params)
{
    const int width = st.width(), height = st.height();
    const Channels ch = st.channels;
    Rendered out;
    for (auto& p : out.rgba)
        p.allocate(width, height);  // every site is written below
    parallel_for_index(size_t(height), [&](size_t row) {
        const int y = int(row);
        for (int x = 0; x < width; ++x) {
            if (params.boundary_trimming
                && st.rho_trim.at(x, y) + params.trim_scale * (st.grain.at(x, y) + params.trim_bias) < 0.f) {
                out.rgba[0].at(x, y) = out.rgba[1].at(x, y) = out.rgba[2].at(x, y) = 1.f;
                out.rgba[3].at(x, y) = 0.f;
                continue;
            }
            const float a = clampf(st.px[ch.alpha()].at(x, y) + st.pf[ch.alpha()].at(x, y), 0.f, 1.f);
            for (int c = 0; c < 3; ++c) {
                float ink = 0.f;
                if (c < ch.pigments)
                    ink = clampf(st.px[c].at(x, y) + st.pf[c].at(x, y), 0.f, 1.f);
                out.rgba[c].at(x, y) = a > 0.f ? 1.f - std::min(ink / a, 1.f) : 1.f;
            }
            out.rgba[3].at(x, y) = a;
        }
    });
    return out;
}

const std::vector<std::string>& aov_names()
{
    static const std::vector<std::string> names = {"water", "velocity", "surface", "flow", "fixture",
                                                   "glue",  "kappa",    "grain",   "alum", "pinning"};
    return names;
}

Aov aov(const State& st, const std::string& name)
{
    const Channels ch = st.channels;
    auto pigments = [&](const std::vector<Plane>& planes, Aov a) {
        const char* names[] = {"C", "M", "Y"};
        for (int c = 0; c < ch.pigments; ++c) {
            a.channels.push_back(c < 3 ? std::string(names[c]) : std::string("P").append(std::to_string(c)));
            a.planes.push_back(&planes[c]);
        }
        return a;
    };
    if (name == "water")
        return {name, {"Y"}, {&st.rho}};
    if (name == "velocity")
        return {name, {"x", "y"}, {&st.ux, &st.uy}};
    if (name == "surface")
        return {name, {"Y"}, {&st.s}};
    if (name == "flow")
        return pigments(st.pf, {name, {}, {}});
    if (name == "fixture")
        return pigments(st.px, {name, {}, {}});
    if (name == "glue")
        return {name, {"Y"}, {&st.pf[ch.glue()]}};
    if (name == "kappa")
        return {name, {"Y"}, {&st.kappa}};
    if (name == "grain")
        return {name, {"Y"}, {&st.grain}};
    if (name == "alum")
        return {name, {"Y"}, {&st.alum}};
    if (name == "pinning")
        return {name, {"Y"}, {&st.pinning}};
    std::string list;
    for (const auto& n : aov_names()) {
        if (!list.empty())
            list += ", ";
        list += n;
    }
    throw Error(ErrorKind::usage, "unknown AOV '" + name + "' (known: " + list + ")");
}

}  // namespace inkplay::sim

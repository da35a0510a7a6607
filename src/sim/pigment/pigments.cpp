#include "sim/pigment/pigments.h"

#include <cctype>
#include <cmath>

namespace inkplay::sim {

const std::vector<Pigment>& published_pigments()
{
    // Curtis, Anderson, Seims, Fleischer, Salesin 1997, "Computer-generated
    // watercolor", Figure 5: K and S per R, G, B, then density, staining, granularity.
    static const std::vector<Pigment> pigments = {
        {"quinacridone-rose", {0.22f, 1.47f, 0.57f}, {0.05f, 0.003f, 0.03f}, 0.02f, 5.5f, 0.81f},
        {"indian-red", {0.46f, 1.07f, 1.50f}, {1.28f, 0.38f, 0.21f}, 0.05f, 7.0f, 0.40f},
        {"cadmium-yellow", {0.10f, 0.36f, 3.45f}, {0.97f, 0.65f, 0.007f}, 0.05f, 3.4f, 0.81f},
        {"hookers-green", {1.62f, 0.61f, 1.64f}, {0.01f, 0.012f, 0.003f}, 0.09f, 1.0f, 0.41f},
        {"cerulean-blue", {1.52f, 0.32f, 0.25f}, {0.06f, 0.26f, 0.40f}, 0.01f, 1.0f, 0.31f},
        {"burnt-umber", {0.74f, 1.54f, 2.10f}, {0.09f, 0.09f, 0.004f}, 0.09f, 9.3f, 0.90f},
        {"cadmium-red", {0.14f, 1.08f, 1.68f}, {0.77f, 0.015f, 0.018f}, 0.02f, 1.0f, 0.63f},
        {"brilliant-orange", {0.13f, 0.81f, 3.45f}, {0.005f, 0.009f, 0.007f}, 0.01f, 1.0f, 0.14f},
        {"hansa-yellow", {0.06f, 0.21f, 1.78f}, {0.50f, 0.88f, 0.009f}, 0.06f, 1.0f, 0.08f},
        {"phthalo-green", {1.55f, 0.47f, 0.63f}, {0.01f, 0.05f, 0.035f}, 0.02f, 1.0f, 0.12f},
        {"french-ultramarine", {0.86f, 0.86f, 0.06f}, {0.005f, 0.005f, 0.09f}, 0.01f, 3.1f, 0.91f},
        {"interference-lilac", {0.08f, 0.11f, 0.07f}, {1.25f, 0.42f, 1.43f}, 0.06f, 1.0f, 0.08f},
        // InkPlay's own: three dyes, each absorbing one channel only and scattering
        // nothing, so that a palette of them shows any colour and one colour alone looks
        // as thesis eq. 6 renders it (a unit of dye passes 2 % of its channel twice:
        // K = -ln(0.02) / 2 is the render's darkest unit of ink, render.cpp). Dissolved,
        // not particles: nothing settles by weight or lifts (density 0: only MoXi's
        // fixture, where the water leaves them, as the thesis ink), and they stain (10:
        // water over a dried wash lifts 5 % of it). The default palette: docs/pigments.md.
        {"dye-cyan", {1.956f, 0.f, 0.f}, {0.f, 0.f, 0.f}, 0.f, 10.f, 0.f},
        {"dye-magenta", {0.f, 1.956f, 0.f}, {0.f, 0.f, 0.f}, 0.f, 10.f, 0.f},
        {"dye-yellow", {0.f, 0.f, 1.956f}, {0.f, 0.f, 0.f}, 0.f, 10.f, 0.f},
    };
    return pigments;
}

std::string pigment_key(std::string_view name)
{
    std::string key;
    for (char c : name) {
        if (c == ' ' || c == '_' || c == '-') {
            if (!key.empty() && key.back() != '-')
                key += '-';
        } else {
            key += char(std::tolower(static_cast<unsigned char>(c)));
        }
    }
    while (!key.empty() && key.back() == '-')
        key.pop_back();
    return key;
}

const Pigment* find_pigment(std::string_view name, const std::vector<Pigment>& extra)
{
    const std::string key = pigment_key(name);
    for (const std::vector<Pigment>* list : {&extra, &published_pigments()})
        for (const Pigment& p : *list)
            if (p.name == key)
                return &p;
    return nullptr;
}

std::string pigment_problem(const Pigment& p)
{
    if (p.name.empty())
        return "a pigment needs a name";
    float total = 0.f;
    for (int c = 0; c < 3; ++c) {
        if (!(p.k[c] >= 0.f && p.s[c] >= 0.f) || !std::isfinite(p.k[c]) || !std::isfinite(p.s[c]))
            return "K and S are finite and >= 0 (absorption and scattering per unit of pigment)";
        total += p.k[c] + p.s[c];
    }
    if (!(total > 0.f))
        return "a pigment that neither absorbs nor scatters is water: give it some K or S";
    if (!(p.density >= 0.f) || !std::isfinite(p.density))
        return "density is finite and >= 0";
    if (!(p.staining >= 0.f) || !std::isfinite(p.staining))
        return "staining is finite and >= 0";
    if (!(p.granularity >= 0.f && p.granularity <= 1.f))
        return "granularity is in [0, 1]";
    return {};
}

}  // namespace inkplay::sim

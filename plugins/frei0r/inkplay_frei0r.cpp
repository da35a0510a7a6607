// The InkPlay frei0r filter: every frame the host hands in is a stamp (RGBA, alpha by
// the thesis' rules), the simulation advances stepsPerFrame steps, and the rendered
// ink is the output frame. One simulation per instance; time going backwards (a seek)
// starts it again, the same time twice gives the same frame again without stepping.
//
// Built a second time with INKPLAY_FREI0R_MIXER2 as `inkplay_map`, a mixer2 (an MLT
// transition): its second input's channels are `second.R`, `second.G`, `second.B` and
// `second.A` for the config's map and matte lines (art direction, where the host can
// hand in a second frame; ffmpeg's frei0r filter cannot).
//
// frei0r wants every double parameter in [0, 1]: each exposed parameter maps 0..1
// linearly onto the parameter table's range, or a slider span inside it where that
// range is open or unbounded (the explanation says which). `config` loads a thesis config file, so every parameter
// of the table is reachable; an exposed parameter the host sets wins over it.

#include "art/direction.h"
#include "app/shot.h"
#include "common/error.h"
#include "common/numbers.h"
#include "config/param_set.h"
#include "config/param_table.h"

extern "C" {  // frei0r.h declares C functions without saying so
#include <frei0r.h>
}

#include <OpenImageIO/strutil.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using inkplay::config::ParamType;

struct Exposed {
    const char* name;  ///< in the parameter table
    /// What 1 means, where the table's range cannot be a slider's (open, unbounded or
    /// too wide to set by hand); 0 means the table's own maximum. The low end is the
    /// table's minimum, or `lo` where that is open.
    double hi = 0, lo = 0;
};

// The main physical parameters, the ones a host's user reaches for.
const Exposed kExposed[] = {
    {"omega", 1.95, 0.05},  // the table's (0, 2) is open: stable LBGK lies strictly inside
    {"speedScale"},
    {"waterAmount"},
    {"glueAmount"},
    {"epsilonS"},
    {"epsilonB"},
    {"stepsPerFrame", 100},  // the table allows 100000; a slider needs a useful span
    {"seed", 100000},        // the table's seed is unbounded
    {"alphaFromImage"},
    {"invertAlpha"},
    {"boundaryTrimming"}};
constexpr int kExposedCount = int(sizeof kExposed / sizeof kExposed[0]);
constexpr int kConfigParam = 0;  // then the exposed ones, from index 1, then the paper
constexpr int kPaperParam = 1 + kExposedCount;  // after them: hosts that pass parameters by position keep theirs
constexpr int kPigmentsParam = 2 + kExposedCount;  // (added later than the paper: last)

const inkplay::config::ParamDef& def_of(int exposed)
{
    return *inkplay::config::find_param(kExposed[exposed].name);
}

/// The values 0 and 1 of a slider.
double slider_lo(int exposed)
{
    const auto& r = def_of(exposed).range;
    return r.min_open || !std::isfinite(r.min) ? kExposed[exposed].lo : r.min;
}
double slider_hi(int exposed)
{
    return kExposed[exposed].hi != 0 ? kExposed[exposed].hi : def_of(exposed).range.max;
}

std::string explanation(int exposed)
{
    const auto& def = def_of(exposed);
    if (def.type == ParamType::boolean)
        return def.description + " (default " + def.default_value + ")";
    return OIIO::Strutil::fmt::format("{} (0..1 = {:g}..{:g}; default {})", def.description, slider_lo(exposed),
                                      slider_hi(exposed), def.default_value);
}

/// The explanations live as long as the library: frei0r keeps the pointers.
const std::vector<std::string>& explanations()
{
    static const std::vector<std::string> all = [] {
        std::vector<std::string> v;
        for (int i = 0; i < kExposedCount; ++i)
            v.push_back(explanation(i));
        return v;
    }();
    return all;
}

#ifdef INKPLAY_FREI0R_MIXER2
constexpr bool kMixer = true;
#else
constexpr bool kMixer = false;
#endif

/// The channels a second input gives (the mixer's): "second.R" ... "second.A".
int second_channel(const std::string& name)
{
    static const char* names[] = {"second.R", "second.G", "second.B", "second.A"};
    for (int c = 0; c < 4; ++c)
        if (name == names[c])
            return c;
    return -1;
}

/// Why the art direction of `d` cannot run here, or "".
std::string refusal(const inkplay::art::Direction& d)
{
    if (d.empty())
        return "";
    if (!kMixer)
        return "art direction (map, object and matte lines) reads channels and Cryptomattes of the input files or a "
               "second input, and a frei0r filter is handed one RGBA frame: it cannot; the inkplay_map transition "
               "(a frei0r mixer2, in MLT) takes maps and mattes from its second input, or direct the shot with the "
               "inkplay CLI or the Python module";
    if (d.uses_cryptomatte())
        return "object lines need a Cryptomatte, and frei0r frames carry none: use matte lines on second.R .. second.A";
    for (const auto& c : d.channels())
        if (!c.sequence.empty() || second_channel(c.channel) < 0)
            return "'" + (c.sequence.empty() ? c.channel : c.sequence + ":" + c.channel)
                   + "': the inkplay_map transition's channels are its second input's second.R, second.G, second.B "
                     "and second.A";
    return "";
}

struct Instance {
    int width = 0, height = 0;
    std::string config;                                  ///< a thesis config file, or ""
    std::string paper;                                   ///< a paper preset, or "" (the config's or default)
    std::string pigments;                                ///< a palette (docs/pigments.md), or "" (the config's)

    /// The text parameter at a frei0r index (config, paper, pigments), else nullptr.
    std::string* text_param(int index)
    {
        return index == kConfigParam ? &config : index == kPaperParam ? &paper : index == kPigmentsParam ? &pigments : nullptr;
    }
    std::optional<double> values[kExposedCount];         ///< set by the host, 0..1
    std::unique_ptr<inkplay::app::Shot> session;         ///< made at the first frame
    inkplay::art::Direction direction;                   ///< the mixer's maps and mattes
    std::string failed;                                  ///< why the settings do not run
    double last_time = -1;
    std::vector<uint32_t> last_output;

    /// `key=value` for each exposed parameter the host set.
    std::vector<std::string> assignments() const
    {
        std::vector<std::string> out;
        for (int i = 0; i < kExposedCount; ++i) {
            if (!values[i])
                continue;
            const double v = slider_lo(i) + *values[i] * (slider_hi(i) - slider_lo(i));
            const auto type = def_of(i).type;
            std::string text = type == ParamType::boolean   ? (*values[i] >= 0.5 ? "true" : "false")
                               : type == ParamType::integer ? std::to_string(std::llround(v))
                                                            : OIIO::Strutil::fmt::format("{:.9g}", v);
            out.push_back(std::string(kExposed[i].name) + "=" + text);
        }
        if (!paper.empty())
            out.push_back("paper=" + paper);
        if (!pigments.empty())
            out.push_back("pigments=" + pigments);
        return out;
    }

    void restart()
    {
        session.reset();
        failed.clear();
        last_time = -1;
    }

    /// The session for the current settings; on bad settings, says why once on stderr.
    inkplay::app::Shot* ready()
    {
        if (session || !failed.empty())
            return session.get();
        try {
            auto params = inkplay::config::resolve_params(config, assignments());
            direction = inkplay::art::direction_of(params);
            if (const std::string why = refusal(direction); !why.empty())
                throw inkplay::Error(inkplay::ErrorKind::config, why);
            session = std::make_unique<inkplay::app::Shot>(std::move(params), width, height, inkplay::app::Shot::Setup{});
            for (const auto& w : session->warnings())
                std::fprintf(stderr, "inkplay frei0r: warning: %s\n", w.c_str());
            if (session->follows())  // (what this host cannot give: said once, as bad settings are)
                std::fprintf(stderr, "inkplay frei0r: warning: temporal = follow: a frei0r host hands over pictures "
                                     "without motion vectors, so nothing is carried: each site takes ink where a "
                                     "frame first covers it (a write-on)\n");
        } catch (const std::exception& e) {
            failed = e.what();
            std::fprintf(stderr, "inkplay frei0r: %s (frames pass through unchanged)\n", failed.c_str());
        }
        return session.get();
    }
};

/// frei0r RGBA8888: bytes R, G, B, A in memory order.
inkplay::sim::FramePixels pixels_of(const uint32_t* frame, int width, int height)
{
    inkplay::sim::FramePixels px;
    for (auto& p : px.rgb)
        p.reset(width, height);
    px.alpha.emplace(width, height);
    const auto* bytes = reinterpret_cast<const unsigned char*>(frame);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const unsigned char* b = bytes + (size_t(y) * width + x) * 4;
            for (int c = 0; c < 3; ++c)
                px.rgb[c].at(x, y) = b[c] / 255.f;  // sRGB bytes are the working space (thesis: byte/255)
            px.alpha->at(x, y) = b[3] / 255.f;
        }
    return px;
}

/// The mixer's art direction: the maps and mattes of `in` from `second`'s channels.
void direct(Instance& in, const uint32_t* second, inkplay::sim::FramePixels& px)
{
    if (in.direction.empty() || !second)
        return;
    inkplay::art::FrameMattes frame;
    const auto* bytes = reinterpret_cast<const unsigned char*>(second);
    for (const auto& c : in.direction.channels()) {
        const int channel = second_channel(c.channel);
        inkplay::image::Plane plane(in.width, in.height);
        for (int y = 0; y < in.height; ++y)
            for (int x = 0; x < in.width; ++x)
                plane.at(x, y) = bytes[(size_t(y) * in.width + x) * 4 + channel] / 255.f;
        frame.channels[c] = std::move(plane);
    }
    inkplay::art::give(inkplay::art::resolve(in.direction, in.session->params(), frame, in.width, in.height), px);
}

void write_frame(const inkplay::sim::Rendered& image, int width, int height, uint32_t* frame)
{
    auto* bytes = reinterpret_cast<unsigned char*>(frame);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            unsigned char* b = bytes + (size_t(y) * width + x) * 4;
            for (int c = 0; c < 4; ++c)  // straight alpha, as frei0r hosts expect
                b[c] = (unsigned char)std::lround(std::fmin(std::fmax(image.rgba[c].at(x, y), 0.f), 1.f) * 255.f);
        }
}

}  // namespace

extern "C" {

int f0r_init() { return 1; }
void f0r_deinit() {}

void f0r_get_plugin_info(f0r_plugin_info_t* info)
{
    info->name = kMixer ? "inkplay_map" : "inkplay";
    info->author = "InkPlay";
    info->plugin_type = kMixer ? F0R_PLUGIN_TYPE_MIXER2 : F0R_PLUGIN_TYPE_FILTER;
    info->color_model = F0R_COLOR_MODEL_RGBA8888;
    info->frei0r_version = FREI0R_MAJOR_VERSION;
    info->major_version = 0;
    info->minor_version = 1;
    info->num_params = 3 + kExposedCount;
    info->explanation = kMixer ? "Ink and watercolour on absorbent paper (MoXi lattice-Boltzmann model), directed: "
                                 "the first input's alpha deposits ink, the second's channels (second.R .. second.A) "
                                 "feed the config's map and matte lines"
                               : "Ink and watercolour on absorbent paper (MoXi lattice-Boltzmann model): each frame's "
                                 "alpha deposits ink that bleeds and dries";
}

void f0r_get_param_info(f0r_param_info_t* info, int index)
{
    if (index == kConfigParam) {
        info->name = "config";
        info->type = F0R_PARAM_STRING;
        info->explanation = "a thesis config file (inkplay -c lists every parameter); the parameters below win";
        return;
    }
    if (index == kPaperParam) {
        info->name = "paper";
        info->type = F0R_PARAM_STRING;
        info->explanation = "the paper: xuan, sized-xuan (default), cold-press, hot-press or blank";
        return;
    }
    if (index == kPigmentsParam) {
        info->name = "pigments";
        info->type = F0R_PARAM_STRING;
        info->explanation = "a palette the colours are split into, rendered by Kubelka-Munk, e.g. \"french-ultramarine, "
                            "burnt-umber\" (inkplay -c lists the library); none: the thesis' ink; empty: the "
                            "config's (by default three dyes)";
        return;
    }
    const int i = index - 1;
    if (i < 0 || i >= kExposedCount)
        return;
    info->name = kExposed[i].name;
    info->type = def_of(i).type == ParamType::boolean ? F0R_PARAM_BOOL : F0R_PARAM_DOUBLE;
    info->explanation = explanations()[i].c_str();
}

f0r_instance_t f0r_construct(unsigned int width, unsigned int height)
{
    if (width == 0 || height == 0)
        return nullptr;
    auto* in = new Instance;
    in->width = int(width);
    in->height = int(height);
    return in;
}

void f0r_destruct(f0r_instance_t instance) { delete static_cast<Instance*>(instance); }

void f0r_set_param_value(f0r_instance_t instance, f0r_param_t param, int index)
{
    auto* in = static_cast<Instance*>(instance);
    if (std::string* text_param = in->text_param(index)) {
        const char* text = *static_cast<f0r_param_string*>(param);
        std::string& value = *text_param;
        if (value != (text ? text : "")) {
            value = text ? text : "";
            in->restart();
        }
        return;
    }
    const int i = index - 1;
    if (i < 0 || i >= kExposedCount)
        return;
    const double v = std::fmin(std::fmax(*static_cast<double*>(param), 0.0), 1.0);
    if (in->values[i] != v) {  // other settings are another simulation
        in->values[i] = v;
        in->restart();
    }
}

void f0r_get_param_value(f0r_instance_t instance, f0r_param_t param, int index)
{
    auto* in = static_cast<Instance*>(instance);
    if (std::string* text_param = in->text_param(index)) {
        *static_cast<f0r_param_string*>(param) = const_cast<char*>(text_param->c_str());
        return;
    }
    const int i = index - 1;
    if (i < 0 || i >= kExposedCount)
        return;
    double value = 0;
    if (in->values[i]) {
        value = *in->values[i];
    } else {  // the table's default, on the slider
        const auto& def = def_of(i);
        const double d = def.type == ParamType::boolean ? (def.default_value == "true" ? 1.0 : 0.0)
                                                        : inkplay::parse_number(def.default_value).value_or(0.0);
        value = def.type == ParamType::boolean ? d : (d - slider_lo(i)) / (slider_hi(i) - slider_lo(i));
    }
    *static_cast<double*>(param) = value;
}

}  // extern "C"

namespace {
/// One frame: `second` is the mixer's second input (nullptr in the filter).
void update(Instance* in, double time, const uint32_t* inframe, const uint32_t* second, uint32_t* outframe)
{
    const size_t n = size_t(in->width) * size_t(in->height);
    if (time < in->last_time)  // a seek backwards: the ink of later frames must not be there
        in->restart();
    if (time == in->last_time && in->last_output.size() == n) {  // the same frame asked for again
        std::copy(in->last_output.begin(), in->last_output.end(), outframe);
        return;
    }
    inkplay::app::Shot* session = in->ready();
    if (!session) {
        std::copy(inframe, inframe + n, outframe);
        return;
    }
    try {
        inkplay::sim::FramePixels pixels = pixels_of(inframe, in->width, in->height);
        direct(*in, second, pixels);
        session->deposit(pixels);
        session->step();
        write_frame(session->render(), in->width, in->height, outframe);
    } catch (const std::exception& e) {  // a diverged simulation: say so, pass the frame through
        std::fprintf(stderr, "inkplay frei0r: at t=%g: %s\n", time, e.what());
        in->failed = e.what();
        in->session.reset();
        std::copy(inframe, inframe + n, outframe);
    }
    in->last_time = time;
    in->last_output.assign(outframe, outframe + n);
}
}  // namespace

extern "C" {

void f0r_update(f0r_instance_t instance, double time, const uint32_t* inframe, uint32_t* outframe)
{
    update(static_cast<Instance*>(instance), time, inframe, nullptr, outframe);
}

void f0r_update2(f0r_instance_t instance, double time, const uint32_t* inframe1, const uint32_t* inframe2,
                 const uint32_t*, uint32_t* outframe)
{
    update(static_cast<Instance*>(instance), time, inframe1, inframe2, outframe);
}

}  // extern "C"

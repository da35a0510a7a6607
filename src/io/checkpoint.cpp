#include "io/checkpoint.h"

#include "common/error.h"
#include "io/frame_writer.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <cstdio>
#include <functional>
#include <type_traits>

namespace inkplay::io {

namespace fs = OIIO::Filesystem;
using OIIO::Strutil::fmt::format;

namespace {

[[noreturn]] void invalid(const std::string& path, const std::string& why)
{
    throw Error(ErrorKind::input_corrupt, path + ": not a valid checkpoint: " + why);
}

}  // namespace

std::string previous_checkpoint_name(const std::string& path)
{
    const std::string ext = fs::extension(path);
    return path.substr(0, path.size() - ext.size()) + ".previous" + ext;
}

std::string state_hash(const sim::State& st)
{
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&](const auto& plane) {
        for (int y = 0; y < plane.height(); ++y) {
            const auto* bytes = reinterpret_cast<const unsigned char*>(plane.row(y));
            for (size_t i = 0; i < size_t(plane.width()) * sizeof(*plane.row(y)); ++i)
                h = (h ^ bytes[i]) * 1099511628211ull;
        }
    };
    sim::for_each_plane(st, [&](const std::string&, const sim::Plane& p) { mix(p); });
    sim::for_each_mask(st, [&](const std::string&, const sim::MaskPlane& p) { mix(p); });
    const long long meta[] = {st.step, st.periodic ? 1 : 0, st.channels.pigments};
    for (long long m : meta)
        for (int b = 0; b < 8; ++b)
            h = (h ^ ((m >> (8 * b)) & 0xff)) * 1099511628211ull;
    return format("{:016x}", h);
}

void write_checkpoint(const std::string& path, const sim::State& st, const CheckpointInfo& info)
{
    std::vector<OutputChannel> channels;
    sim::for_each_plane(st, [&](const std::string& name, const sim::Plane& p) { channels.push_back({name, &p}); });
    std::vector<sim::Plane> masks;  // the masks as floats (exact: 0 or 1)
    masks.reserve(2);
    sim::for_each_mask(st, [&](const std::string& name, const sim::MaskPlane& m) {
        sim::Plane& p = masks.emplace_back(m.width(), m.height(), sim::Plane::Uninitialized{});
        for (int y = 0; y < m.height(); ++y)
            for (int x = 0; x < m.width(); ++x)
                p.at(x, y) = m.at(x, y);
        channels.push_back({name, &p});
    });
    WriteOptions options;
    options.compression = "zip";  // lossless
    options.data_type = "float";
    options.metadata = {{"inkplay:kind", "checkpoint"},
                        {"inkplay:step", std::to_string(info.step)},
                        {"inkplay:next_frame", std::to_string(info.next_frame)},
                        {"inkplay:steps_done", std::to_string(info.steps_done)},
                        {"inkplay:pigments", std::to_string(st.channels.pigments)},
                        {"inkplay:periodic", st.periodic ? "1" : "0"},
                        {"inkplay:params", info.params},
                        {"inkplay:input", info.input},
                        {"inkplay:state_hash", state_hash(st)}};
    // Keep the one it replaces: a crash while writing leaves the previous valid.
    const std::string previous = previous_checkpoint_name(path);
    const std::string staged = path + ".new.exr";
    write_frame_atomic(staged, channels, options);
    if (fs::exists(path) && std::rename(path.c_str(), previous.c_str()) != 0)
        throw Error(ErrorKind::output, previous + ": cannot keep the previous checkpoint");
    if (std::rename(staged.c_str(), path.c_str()) != 0)
        throw Error(ErrorKind::output, path + ": cannot write the checkpoint");
}

std::pair<sim::State, CheckpointInfo> read_checkpoint(const std::string& path)
{
    if (!fs::exists(path))
        throw Error(ErrorKind::input_missing, path + ": no such checkpoint");
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        invalid(path, OIIO::geterror());
    const OIIO::ImageSpec spec = in->spec();
    if (spec.get_string_attribute("inkplay:kind") != "checkpoint")
        invalid(path, "not written by inkplay --checkpoint-every");
    sim::Channels channels;
    channels.pigments = spec.get_int_attribute("inkplay:pigments", 3);
    sim::State st(spec.width, spec.height, channels);
    st.periodic = spec.get_string_attribute("inkplay:periodic") == "1";
    st.step = std::stoll(spec.get_string_attribute("inkplay:step", "0"));
    std::vector<float> data(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeFloat, data.data()) || in->has_error())
        invalid(path, in->geterror());
    auto take = [&](const std::string& name, auto& plane) {
        const int c = spec.channelindex(name);
        if (c < 0)
            invalid(path, "no channel " + name);
        using Value = std::remove_reference_t<decltype(plane.at(0, 0))>;  // float, or a 0/1 mask
        for (int y = 0; y < spec.height; ++y)
            for (int x = 0; x < spec.width; ++x)
                plane.at(x, y) = Value(data[(size_t(y) * spec.width + x) * spec.nchannels + c]);
    };
    sim::for_each_plane(st, take);
    sim::for_each_mask(st, take);
    if (state_hash(st) != spec.get_string_attribute("inkplay:state_hash"))
        invalid(path, "its planes do not match the hash stored in it (damaged)");
    CheckpointInfo info;
    info.step = st.step;
    info.next_frame = std::stoi(spec.get_string_attribute("inkplay:next_frame", "0"));
    info.steps_done = std::stoi(spec.get_string_attribute("inkplay:steps_done", "0"));
    info.params = spec.get_string_attribute("inkplay:params");
    info.input = spec.get_string_attribute("inkplay:input");
    return {std::move(st), std::move(info)};
}

std::optional<LoadedCheckpoint> load_newest_checkpoint(const std::string& path, std::string& rejected)
{
    for (const std::string& candidate : {path, previous_checkpoint_name(path)}) {
        if (!fs::exists(candidate))
            continue;
        try {
            auto [state, info] = read_checkpoint(candidate);
            return LoadedCheckpoint{candidate, std::move(state), std::move(info)};
        } catch (const Error& e) {
            rejected += std::string(rejected.empty() ? "" : "; ") + e.what();
        }
    }
    return std::nullopt;
}

}  // namespace inkplay::io

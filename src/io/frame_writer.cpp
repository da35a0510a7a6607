#include "io/frame_writer.h"

#include "io/half_pixels.h"

#include "common/error.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <memory>
#include <regex>
#include <signal.h>
#include <unistd.h>

namespace inkplay::io {

using OIIO::Strutil::fmt::format;
namespace fs = OIIO::Filesystem;

FileFormat format_of(const std::string& path)
{
    const std::string ext = OIIO::Strutil::lower(fs::extension(path));
    if (ext == ".tif" || ext == ".tiff")
        return FileFormat::tiff;
    if (ext == ".exr")
        return FileFormat::exr;
    return FileFormat::other;
}

/// EXR's default: zlib's levels 1-3 use its fast matcher, 4-9 its lazy one. Level 3
/// against OpenEXR's default 4, measured while the simulation runs: a 720x576 demo
/// frame written in 13.9 ms instead of 18.9, a 1920x1080 one in 50 instead of 69, for
/// files ~7 % larger (the demo's 75 frames). On a two-core farm node the writer's time
/// comes out of the simulation's.
constexpr const char* kExrZip = "zip:3";

std::string resolve_compression(const std::string& requested, const std::string& path)
{
    const FileFormat f = format_of(path);
    if (requested == "auto")
        return f == FileFormat::exr ? kExrZip : "none";
    static const std::vector<std::string> tiff = {"none", "lzw", "zip", "jpeg"};
    static const std::vector<std::string> exr = {"none", "zip", "zips", "piz", "dwaa", "dwab", "rle"};
    const auto& known = f == FileFormat::exr ? exr : tiff;
    if (f == FileFormat::other)
        return requested;
    // zip:N and zips:N: deflate level N (1-9, as the parameter table checks); no other
    // compression takes a level
    const size_t colon = requested.find(':');
    const std::string name = requested.substr(0, colon);
    const bool level_ok = colon == std::string::npos || name == "zip" || name == "zips";
    if (!level_ok || std::find(known.begin(), known.end(), name) == known.end())
        throw Error(ErrorKind::config, format("compression '{}' is not available for {} (use one of: {})", requested,
                                              path, OIIO::Strutil::join(known, ", ")));
    return requested;
}

std::string resolve_data_type(const std::string& requested, const std::string& path)
{
    const FileFormat f = format_of(path);
    if (requested == "auto")
        return f == FileFormat::exr ? "half" : "uint8";
    if (f == FileFormat::exr && (requested == "uint8" || requested == "uint16"))
        throw Error(ErrorKind::config, "outputDataType '" + requested + "' is not available for EXR " + path
                                           + " (use half or float)");
    return requested;
}

std::string temp_name_for(const std::string& path)
{
    const std::string dir = fs::parent_path(path);
    return (dir.empty() ? std::string() : dir + "/") + "." + fs::filename(path) + ".inkplay-"
           + std::to_string(::getpid()) + ".tmp";
}

std::vector<std::string> remove_stale_temp_files(const std::string& folder)
{
    static const std::regex ours(R"(^\..+\.inkplay-([0-9]+)\.tmp$)");
    std::vector<std::string> removed;
    std::vector<std::string> names;
    OIIO::Filesystem::get_directory_entries(folder.empty() ? "." : folder, names);
    for (const auto& path : names) {
        std::smatch m;
        const std::string name = fs::filename(path);
        if (!std::regex_match(name, m, ours))
            continue;
        const pid_t pid = pid_t(std::stol(m[1].str()));
        if (pid == ::getpid() || (::kill(pid, 0) == 0 || errno == EPERM))
            continue;  // a live run's file (maybe another farm task in this folder)
        if (std::remove(path.c_str()) == 0)
            removed.push_back(path);
    }
    return removed;
}

bool is_complete_image(const std::string& path)
{
    if (!fs::exists(path))
        return false;
    auto in = OIIO::ImageInput::open(path);
    return in && in->spec().width > 0;
}

namespace {

OIIO::TypeDesc type_of(const std::string& name)
{
    if (name == "uint8") return OIIO::TypeDesc::UINT8;
    if (name == "uint16") return OIIO::TypeDesc::UINT16;
    if (name == "half") return OIIO::TypeDesc::HALF;
    return OIIO::TypeDesc::FLOAT;
}

/// Flushes the file's data to the device: a full disk shows up here at the latest.
bool sync_file(const std::string& path, std::string& why)
{
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
        why = std::strerror(errno);
        if (fd >= 0)
            ::close(fd);
        return false;
    }
    ::close(fd);
    return true;
}

/// Rows per write_scanlines call: whole line blocks of the EXR compressions (16 for
/// zip, 32 for piz and dwaa) and a band small enough to stay in cache, so the frame is
/// never held interleaved as a whole (that copy was 16 bytes per site for RGBA).
constexpr int kBandRows = 64;

/// Interleaves the planes row by row and hands them to OIIO a band at a time: as
/// halves converted by us for half files (vectorised, the same bits as OIIO's), as
/// floats otherwise (OIIO converts to the file's integer type).
bool write_bands(OIIO::ImageOutput& out, const std::vector<OutputChannel>& channels, bool halves)
{
    const int w = channels[0].plane->width(), h = channels[0].plane->height();
    const size_t nch = channels.size(), row_values = size_t(w) * nch;
    std::unique_ptr<float[]> row(new float[row_values]);
    std::unique_ptr<float[]> float_band(halves ? nullptr : new float[row_values * kBandRows]);
    std::unique_ptr<std::uint16_t[]> half_band(halves ? new std::uint16_t[row_values * kBandRows] : nullptr);
    for (int y0 = 0; y0 < h; y0 += kBandRows) {
        const int y1 = std::min(h, y0 + kBandRows);
        for (int y = y0; y < y1; ++y) {
            float* interleaved = halves ? row.get() : float_band.get() + (y - y0) * row_values;
            for (size_t c = 0; c < nch; ++c) {
                const float* plane_row = channels[c].plane->row(y);
                if (const sim::Plane* times = channels[c].times) {
                    const float* times_row = times->row(y);
                    for (int x = 0; x < w; ++x)
                        interleaved[x * nch + c] = plane_row[x] * times_row[x];
                } else {
                    for (int x = 0; x < w; ++x)
                        interleaved[x * nch + c] = plane_row[x];
                }
            }
            if (halves)
                floats_to_halves(interleaved, half_band.get() + (y - y0) * row_values, row_values);
        }
        const bool ok = halves ? out.write_scanlines(y0, y1, 0, OIIO::TypeHalf, half_band.get())
                               : out.write_scanlines(y0, y1, 0, OIIO::TypeFloat, float_band.get());
        if (!ok)
            return false;
    }
    return true;
}

}  // namespace

void write_frame_atomic(const std::string& path, const std::vector<OutputChannel>& channels,
                        const WriteOptions& options)
{
    if (channels.empty())
        throw Error(ErrorKind::internal, "no channels to write to " + path);
    const int w = channels[0].plane->width(), h = channels[0].plane->height();
    const int nch = int(channels.size());
    OIIO::ImageSpec spec(w, h, nch, type_of(options.data_type));
    spec.channelnames.clear();
    for (const auto& c : channels)
        spec.channelnames.push_back(c.name);
    spec.alpha_channel = -1;
    for (int c = 0; c < nch; ++c)
        if (channels[c].name == "A")
            spec.alpha_channel = c;
    spec.attribute("compression", options.compression);
    if (options.unassociated_alpha)
        spec.attribute("oiio:UnassociatedAlpha", 1);
    // OIIO 2.4 with libtiff 4.5 reports a failed (empty) Exif directory on every
    // TIFF close; we write no Exif, so we ask for none and keep close() errors fatal.
    spec.attribute("tiff:write_exif", 0);
    for (const auto& [key, value] : options.metadata)
        spec.attribute(key, value);

    const std::string tmp = temp_name_for(path);
    auto fail = [&](const std::string& why) {
        std::remove(tmp.c_str());
        throw Error(ErrorKind::output, path + ": cannot write: " + why);
    };
    auto out = OIIO::ImageOutput::create(path);
    if (!out)
        fail("no image format for this file name (" + OIIO::geterror() + ")");
    if (!out->open(tmp, spec)) {
        const std::string why = out->geterror();
        fail(why.empty() ? std::strerror(errno) : why);
    }
    const bool wrote = write_bands(*out, channels, spec.format == OIIO::TypeDesc::HALF);
    std::string why = out->geterror();
    const bool closed = out->close();
    if (why.empty())
        why = out->geterror();
    if (!wrote || !closed || !why.empty())
        fail(why.empty() ? "write failed (disk full?)" : why);
    if (!sync_file(tmp, why))
        fail(why);
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
        fail(std::strerror(errno));
}

}  // namespace inkplay::io

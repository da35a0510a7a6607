#include "io/frame_writer.h"

#include "io/checked_file_output.h"
#include "io/half_pixels.h"

#include "common/error.h"
#include "common/numbers.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <memory>
#include <optional>
#include <regex>
#include <signal.h>
#include <sys/statvfs.h>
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

std::string this_host()
{
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0 || !name[0])
        return "unknown-host";
    std::string host(name);
    for (char& c : host)  // a file name's part
        if (!std::isalnum((unsigned char)c) && c != '.' && c != '-')
            c = '-';
    return host;
}

std::string temp_name_for(const std::string& path)
{
    // The host and the process: on a shared (NFS) output folder, runs of other hosts
    // have their own names, and only a run of this host can tell whether a pid is alive.
    const std::string dir = fs::parent_path(path);
    return (dir.empty() ? std::string() : dir + "/") + "." + fs::filename(path) + ".inkplay-" + this_host() + "-"
           + std::to_string(::getpid()) + ".tmp";
}

std::vector<std::string> remove_stale_temp_files(const std::string& folder)
{
    static const std::regex ours(R"(^\..+\.inkplay-(.+)-([0-9]+)\.tmp$)");
    const std::string host = this_host();
    std::vector<std::string> removed;
    std::vector<std::string> names;
    OIIO::Filesystem::get_directory_entries(folder.empty() ? "." : folder, names);
    for (const auto& path : names) {
        std::smatch m;
        const std::string name = fs::filename(path);
        if (!std::regex_match(name, m, ours) || m[1].str() != host)
            continue;  // not ours, or another host's (its runs may be alive)
        const auto pid = parse_integer<pid_t>(m[2].str());
        if (!pid || *pid == ::getpid() || (::kill(*pid, 0) == 0 || errno == EPERM))
            continue;  // a live run's file (maybe another farm task in this folder)
        if (std::remove(path.c_str()) == 0)
            removed.push_back(path);
    }
    return removed;
}

void sync_directory(const std::string& path)
{
    // A rename is durable once the folder holding it is on the device.
    const std::string folder = fs::parent_path(path).empty() ? "." : fs::parent_path(path);
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        ::fsync(fd);
        ::close(fd);
    }
}

std::optional<std::string> decode_failure(const std::string& path)
{
    if (!fs::exists(path))
        return std::string("missing");
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        return OIIO::geterror();
    // Every pixel, in the file's own type: a truncated chunk or offset table fails
    // here (the header alone reads).
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<unsigned char> pixels(spec.image_bytes(true));
    if (spec.width <= 0 || !in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeUnknown, pixels.data()) || in->has_error()) {
        const std::string why = in->geterror();
        return why.empty() ? std::string("its pixels do not decode") : why;
    }
    return std::nullopt;
}

namespace {

OIIO::TypeDesc type_of(const std::string& name)
{
    if (name == "uint8") return OIIO::TypeDesc::UINT8;
    if (name == "uint16") return OIIO::TypeDesc::UINT16;
    if (name == "half") return OIIO::TypeDesc::HALF;
    return OIIO::TypeDesc::FLOAT;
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
                if (const image::Plane* times = channels[c].times) {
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

/// Why writing `path` failed, in the operating system's words where it can tell
/// ("No space left on device", "Read-only file system", "Permission denied"), with
/// the image library's message after it: the errno the failure left, or else what
/// the folder says of itself.
std::string write_failure(const std::string& path, int error, const std::string& library)
{
    std::string cause;
    switch (error) {
    case ENOSPC: case EDQUOT: case EROFS: case EACCES: case EPERM: case EIO: case EFBIG:
        cause = std::strerror(error);
        break;
    default: {
        const std::string folder = fs::parent_path(path).empty() ? "." : fs::parent_path(path);
        struct statvfs info {};
        if (::statvfs(folder.c_str(), &info) == 0) {
            if (info.f_flag & ST_RDONLY)
                cause = std::strerror(EROFS);
            else if (info.f_bfree == 0 || info.f_ffree == 0)
                cause = std::strerror(ENOSPC);
        }
        if (cause.empty() && ::access(folder.c_str(), W_OK) != 0)
            cause = std::strerror(errno);
    }
    }
    if (cause.empty())
        return library.empty() ? "write failed" : library;
    cause[0] = char(std::tolower((unsigned char)cause[0]));
    return library.empty() ? cause : cause + " (" + library + ")";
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
    if (options.chromaticities.size() == 8)
        spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), options.chromaticities.data());

    const std::string tmp = temp_name_for(path);
    auto fail = [&](int error, const std::string& why) {
        const std::string cause = write_failure(tmp, error, why);  // (before the temp file goes)
        std::remove(tmp.c_str());
        throw Error(ErrorKind::output, path + ": cannot write: " + cause);
    };
    auto out = OIIO::ImageOutput::create(path);
    if (!out)
        fail(0, "no image format for this file name (" + OIIO::geterror() + ")");
    // Every byte goes through our checked proxy (checked_file_output.h); a format
    // without proxies is written by its library and then decoded in full instead.
    std::optional<CheckedFileOutput> file;
    OIIO::Filesystem::IOProxy* proxy = nullptr;
    if (out->supports("ioproxy")) {
        proxy = &file.emplace(tmp);
        if (file->failure())
            fail(file->failure(), "");
        spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    }
    errno = 0;
    if (!out->open(tmp, spec)) {
        const int error = file && file->failure() ? file->failure() : errno;
        fail(error, out->geterror());
    }
    errno = 0;
    const bool wrote = write_bands(*out, channels, spec.format == OIIO::TypeDesc::HALF);
    int error = errno;
    std::string why = out->geterror();
    const bool closed = out->close();
    if (error == 0)
        error = errno;
    if (why.empty())
        why = out->geterror();
    if (file) {
        const bool on_device = file->finish();
        if (file->failure())  // the operating system's word first: it names the cause
            error = file->failure();
        if (!on_device && why.empty())
            why = "a write to the file failed";
    }
    if (!wrote || !closed || !why.empty() || (file && file->failure()))
        fail(error, why);
    if (!file) {
        const int fd = ::open(tmp.c_str(), O_RDONLY);
        if (fd < 0 || ::fsync(fd) != 0) {
            error = errno;
            if (fd >= 0)
                ::close(fd);
            fail(error, "");
        }
        ::close(fd);
        if (const auto broken = decode_failure(tmp))
            fail(0, "it does not read back whole (" + *broken + ")");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
        fail(errno, "rename");
    sync_directory(path);
}

}  // namespace inkplay::io

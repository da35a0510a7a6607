#pragma once
/// \file frame_writer.h
/// Writes a frame so that no partial file ever stands under its final name: a temp
/// file in the target folder, every write and the fsync checked (checked_file_output.h),
/// then rename.

#include "image/plane.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace inkplay::io {

struct OutputChannel {
    std::string name;         ///< "R", "A", "water.Y", "velocity.x" ...
    const image::Plane* plane;
    const image::Plane* times = nullptr;  ///< written as plane x times (colour premultiplied by alpha)
};

struct WriteOptions {
    std::string compression = "none";  ///< validated with resolve_compression()
    std::string data_type = "float";   ///< uint8 uint16 half float
    bool unassociated_alpha = false;   ///< TIFF: colour is not premultiplied
    std::vector<std::pair<std::string, std::string>> metadata;  ///< string attributes
    std::vector<float> chromaticities;  ///< EXR: the primaries and white (8 floats), when known
};

enum class FileFormat { tiff, exr, other };
FileFormat format_of(const std::string& path);

/// The compression to write `path` with; "auto" gives none for TIFF (thesis) and
/// zip at deflate level 3 for EXR (see kExrZip). zip and zips take a level, as in
/// zip:9. A name the format does not know is an Error(config), never zip.
std::string resolve_compression(const std::string& requested, const std::string& path);
/// The pixel type; "auto" gives uint8 for TIFF (thesis) and half for EXR.
std::string resolve_data_type(const std::string& requested, const std::string& path);

/// Throws Error(output) naming the file and the cause; the temp file is removed.
void write_frame_atomic(const std::string& path, const std::vector<OutputChannel>& channels,
                        const WriteOptions& options);

/// The temp name write_frame_atomic uses for `path`: a dot file in the same folder,
/// named with this host and this process.
std::string temp_name_for(const std::string& path);

/// Removes temp files of write_frame_atomic in `folder` left by runs of this host that
/// are no longer alive (killed mid-write); returns their names. Other hosts' files are
/// left alone: on a shared folder their runs may be writing them.
std::vector<std::string> remove_stale_temp_files(const std::string& folder);

/// This host's name, as a part of a file name.
std::string this_host();

/// fsyncs the folder holding `path`: a rename into it is then durable.
void sync_directory(const std::string& path);

/// Why `path` is not a whole image ("missing", or the library's message when a pixel
/// does not decode), or nothing when every pixel decodes. For the frames a run keeps
/// (--skip-existing) or relies on (--resume): a file another program or an earlier
/// version truncated still has a header that reads.
std::optional<std::string> decode_failure(const std::string& path);

}  // namespace inkplay::io

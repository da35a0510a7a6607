#pragma once
/// \file exr_header_check.h
/// A walk over an OpenEXR file's header attributes before OpenEXR parses them:
/// OpenEXR 3.1 (Debian 12) allocates whatever size an attribute claims, so a
/// corrupt header can ask for gigabytes (found by fuzz_frame_reader). Every claimed
/// size must fit in the file.

#include <optional>
#include <string>

namespace inkplay::io {

/// For a file that starts with the EXR magic number: why its header is corrupt, or
/// nothing if every attribute of every part fits in the file. Other files: nothing.
std::optional<std::string> exr_header_problem(const std::string& path);

}  // namespace inkplay::io

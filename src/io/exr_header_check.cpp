#include "io/exr_header_check.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/strutil.h>

#include <cstdint>
#include <fstream>

namespace inkplay::io {

namespace {
/// A name from the file as it can be printed: other bytes as \xNN.
std::string printable(const std::string& name)
{
    std::string out;
    for (unsigned char c : name)
        out += (c >= 0x20 && c < 0x7f) ? std::string(1, char(c)) : OIIO::Strutil::fmt::format("\\x{:02x}", c);
    return out;
}
}  // namespace

std::optional<std::string> exr_header_problem(const std::string& path)
{
    using OIIO::Strutil::fmt::format;
    std::ifstream in(path, std::ios::binary);
    unsigned char head[8];
    if (!in.read(reinterpret_cast<char*>(head), 8) || head[0] != 0x76 || head[1] != 0x2f || head[2] != 0x31
        || head[3] != 0x01)
        return std::nullopt;  // not EXR (or too short to say): the image library decides
    const std::uint64_t file_size = OIIO::Filesystem::file_size(path);
    const bool multipart = head[5] & 0x10;  // version flags (bits 8-31): 0x1000 multi-part
    const std::size_t max_name = (head[5] & 0x04) ? 255 : 31;  // 0x400: long names
    // A name or type: a NUL-terminated string of at most max_name characters.
    auto read_name = [&](std::string& out) {
        out.clear();
        char c;
        while (in.get(c) && c != '\0') {
            if (out.size() == max_name)
                return false;
            out += c;
        }
        return bool(in);
    };
    for (int part = 0;; ++part) {
        std::string name, type;
        if (!read_name(name))
            return format("header of part {} ends before it is complete", part);
        if (name.empty())  // the end of a multi-part header list (or an empty header: OpenEXR says no)
            return std::nullopt;
        for (;;) {  // the attributes of this part, until an empty name
            if (!read_name(type))
                return format("attribute '{}' has no type name", printable(name));
            unsigned char size_bytes[4];
            if (!in.read(reinterpret_cast<char*>(size_bytes), 4))
                return format("attribute '{}' has no size", printable(name));
            const std::int32_t size = std::int32_t(std::uint32_t(size_bytes[0]) | std::uint32_t(size_bytes[1]) << 8
                                                   | std::uint32_t(size_bytes[2]) << 16
                                                   | std::uint32_t(size_bytes[3]) << 24);
            const std::uint64_t at = std::uint64_t(in.tellg());
            if (size < 0 || at + std::uint64_t(size) > file_size)
                return format("attribute '{}' ({}) claims {} bytes, the file has {} left", printable(name),
                              printable(type), size, file_size - at);
            in.seekg(size, std::ios::cur);
            if (!read_name(name))
                return format("header of part {} ends before it is complete", part);
            if (name.empty())
                break;
        }
        if (!multipart)
            return std::nullopt;
    }
}

}  // namespace inkplay::io

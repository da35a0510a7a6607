// Reading and writing frames: atomic writes, compression names, alpha association.

#include "common/error.h"
#include "io/frame_reader.h"
#include "io/frame_writer.h"
#include "test_files.h"

#include <doctest/doctest.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

using namespace inkplay;
using namespace inkplay::io;

namespace {
std::array<sim::Plane, 4> rgba(float r, float a)
{
    std::array<sim::Plane, 4> p;
    for (auto& q : p)
        q.reset(6, 4);
    p[0].fill(r);
    p[1].fill(0.25f);
    p[2].fill(0.75f);
    p[3].fill(a);
    return p;
}
std::vector<OutputChannel> channels(std::array<sim::Plane, 4>& p)
{
    return {{"R", &p[0]}, {"G", &p[1]}, {"B", &p[2]}, {"A", &p[3]}};
}
}  // namespace

TEST_CASE("compression_names_are_checked_per_format")
{
    CHECK(resolve_compression("auto", "a.tif") == "none");
    CHECK(resolve_compression("auto", "a.exr") == "zip");
    CHECK(resolve_compression("lzw", "a.tiff") == "lzw");
    CHECK(resolve_compression("dwaa", "a.exr") == "dwaa");
    CHECK_THROWS_AS(resolve_compression("piz", "a.tif"), Error);
    CHECK_THROWS_AS(resolve_compression("lzw", "a.exr"), Error);
    CHECK(resolve_data_type("auto", "a.tif") == "uint8");
    CHECK(resolve_data_type("auto", "a.exr") == "half");
    CHECK_THROWS_AS(resolve_data_type("uint8", "a.exr"), Error);
}

TEST_CASE("a_written_exr_reads_back_with_its_channels_and_compression")
{
    test::TempDir dir;
    auto p = rgba(0.5f, 0.5f);
    WriteOptions o;
    o.compression = "piz";
    o.data_type = "float";
    write_frame_atomic(dir / "f.exr", channels(p), o);
    auto in = OIIO::ImageInput::open(dir / "f.exr");
    REQUIRE(in);
    CHECK(in->spec().get_string_attribute("compression") == "piz");
    CHECK(in->spec().nchannels == 4);
    const RawFrame frame = read_frame(dir / "f.exr");
    // EXR is premultiplied: 0.5 with alpha 0.5 reads back as 1.0 unpremultiplied.
    CHECK(frame.rgb[0].at(3, 2) == doctest::Approx(1.f));
    CHECK(frame.alpha->at(3, 2) == 0.5f);
    CHECK_FALSE(OIIO::Filesystem::exists(temp_name_for(dir / "f.exr")));
}

TEST_CASE("an_unassociated_tiff_keeps_its_colour")
{
    test::TempDir dir;
    auto p = rgba(0.4f, 0.5f);
    WriteOptions o;
    o.data_type = "uint16";
    o.unassociated_alpha = true;
    write_frame_atomic(dir / "f.tif", channels(p), o);
    const RawFrame frame = read_frame(dir / "f.tif");
    CHECK(frame.rgb[0].at(1, 1) == doctest::Approx(0.4f).epsilon(1e-4));
}

TEST_CASE("a_write_into_a_missing_folder_fails_cleanly")
{
    test::TempDir dir;
    auto p = rgba(0.4f, 1.f);
    try {
        write_frame_atomic(dir / "missing/f.exr", channels(p), WriteOptions{});
        FAIL("no error");
    } catch (const Error& e) {
        CHECK(e.kind() == ErrorKind::output);
        CHECK(std::string(e.what()).find("missing/f.exr: cannot write") != std::string::npos);
    }
}

TEST_CASE("bad_files_are_named_with_the_cause")
{
    test::TempDir dir;
    auto expect = [&](const std::string& path, ErrorKind kind, const std::string& text) {
        try {
            read_frame(path);
            FAIL("no error for " << path);
        } catch (const Error& e) {
            CHECK(e.kind() == kind);
            CHECK_MESSAGE(std::string(e.what()).find(text) != std::string::npos, e.what());
        }
    };
    expect(dir / "none.exr", ErrorKind::input_missing, "none.exr: no such file");
    expect(dir.write("empty.tif", ""), ErrorKind::input_corrupt, "empty.tif: empty file");
    expect(dir.write("text.exr", "this is not an image"), ErrorKind::input_corrupt, "text.exr:");
    // An EXR header attribute that claims more bytes than the file has: OpenEXR 3.1
    // would allocate them (fuzz_frame_reader found one asking for gigabytes).
    std::string huge("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
    huge += std::string("comments\0string\0", 16) + std::string("\xff\xff\xff\x7f", 4) + "ink";
    expect(dir.write("huge.exr", huge), ErrorKind::input_corrupt,
           "huge.exr: not a valid EXR file: attribute 'comments' (string) claims 2147483647 bytes, the file has 3 left");
}

// libFuzzer target: any bytes as an input frame, as TIFF and as EXR. The reader must
// answer with a frame or an inkplay::Error, never crash, hang or allocate wildly.

#include "common/error.h"
#include "io/frame_reader.h"

#include <OpenImageIO/imageio.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    OIIO::attribute("threads", 1);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const std::string base = "/tmp/inkplay-fuzz-" + std::to_string(::getpid());
    // At most 16 M pixels (4096x4096), as image fuzzers commonly cap: a header mutated
    // to a 16K frame is a valid frame, and zeroing its planes under AddressSanitizer
    // alone takes seconds, longer than the time an input is given.
    inkplay::io::ReadOptions options;
    options.max_pixels = 1ll << 24;
    for (const char* ext : {".tif", ".exr"}) {
        const std::string path = base + ext;
        if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
            std::fwrite(data, 1, size, f);
            std::fclose(f);
        }
        try {
            const inkplay::io::RawFrame frame = inkplay::io::read_frame(path, options);
            (void)frame.rgb[0].at(0, 0);
        } catch (const inkplay::Error&) {
        }
        std::remove(path.c_str());
    }
    return 0;
}

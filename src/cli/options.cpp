#include "cli/options.h"

#include "common/error.h"
#include "common/numbers.h"

#include <OpenImageIO/argparse.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>


namespace inkplay::cli {

namespace {

/// --map PARAM=SOURCE:LO:HI[:FROM:TO] as the config line "map PARAM, SOURCE, LO, HI[, FROM, TO]" (a
/// separate sequence's source is PATTERN:CHANNEL, so the numbers are counted from the end).
std::string map_assignment(const std::string& arg)
{
    const size_t eq = arg.find('=');
    if (eq == std::string::npos)
        return "map " + arg;  // (refused: "expected key=value")
    const auto fields = OIIO::Strutil::splits(arg.substr(eq + 1), ":");
    auto numeric = [&](size_t from) {
        for (size_t i = from; i < fields.size(); ++i)
            if (!parse_number(fields[i]))
                return false;
        return true;
    };
    const size_t numbers = fields.size() >= 5 && numeric(fields.size() - 4) ? 4 : 2;
    if (fields.size() <= numbers)
        return "map " + arg.substr(0, eq) + "=" + OIIO::Strutil::join(fields, ",");  // (refused by the table)
    const std::vector<std::string> source(fields.begin(), fields.end() - long(numbers));
    std::vector<std::string> values = {OIIO::Strutil::join(source, ":")};
    values.insert(values.end(), fields.end() - long(numbers), fields.end());
    return "map " + arg.substr(0, eq) + "=" + OIIO::Strutil::join(values, ",");
}

void build(OIIO::ArgParse& ap, Options& o)
{
    using Args = OIIO::cspan<const char*>;
    auto last = [](Args a) { return std::string(a[a.size() - 1]); };
    ap.intro("inkplay " INKPLAY_VERSION " -- watercolour and ink on absorbent paper (MoXi / InkPlay)")
        .usage("inkplay [CONFIG.txt] [IN_PATTERN] [-o OUT_PATTERN] [--frames RANGE] [options]")
        .add_help(false)
        .exit_on_error(false);
    ap.arg("filename").hidden().action([&](Args a) { o.positional.push_back(last(a)); });
    ap.separator("Input and output:");
    ap.arg("-o").nargs(1).metavar("OUT_PATTERN").help("write frames here (oiiotool patterns: out.#.exr, out.%04d.tif)")
        .action([&](Args a) { o.output = last(a); });
    ap.arg("--frames").nargs(1).metavar("RANGE").help("frames to run, e.g. 1001-1100 or 1-100x2")
        .action([&](Args a) { o.frames = last(a); });
    ap.arg("--aov").nargs(1).metavar("LIST")
        .help("extra EXR layers: water,velocity,surface,flow,fixture,glue,kappa,grain,alum,pinning,height,"
              "evaporation,motion,direction")
        .action([&](Args a) { o.aov = last(a); });
    ap.arg("--colorconfig").nargs(1).metavar("FILE").help("OCIO config (default: $OCIO, then the shipped one)")
        .action([&](Args a) { o.colorconfig = last(a); });
    ap.separator("Parameters:");
    ap.arg("--set").nargs(1).metavar("KEY=VALUE").help("override a parameter (repeatable): --set omega=0.9")
        .action([&](Args a) { o.sets.push_back(last(a)); });
    ap.arg("--map").nargs(1).metavar("PARAM=CHANNEL:LO:HI")
        .help("a parameter per site from a channel (repeatable; docs/art-direction.md): --map waterAmount=ctrl.R:0.5:4, "
              "a separate sequence's: ctrl.#.exr:R:0.5:4, the channel's from..to: Z:4:0.5:2:30")
        .action([&](Args a) { o.sets.push_back(map_assignment(last(a))); });
    ap.arg("-c").help("list every parameter: syntax, default, range, description")
        .action([&](Args) { o.list_params = true; });
    ap.arg("--config").help("same as -c").action([&](Args) { o.list_params = true; });
    ap.arg("--check").nargs(1).metavar("CONFIG").help("validate a config and print every resolved parameter")
        .action([&](Args a) { o.check = last(a); });
    ap.separator("Running:");
    ap.arg("--threads").nargs(1).metavar("N").help("worker threads (default: all cores)")
        .action([&](Args a) {
            const std::string v = last(a);
            const auto n = parse_integer<int>(v);
            if (!n || *n < 0 || *n > 1024)
                throw Error(ErrorKind::usage, "--threads: '" + v + "' is not a thread count");
            o.threads = *n;
        });
    ap.arg("--checkpoint-every").nargs(1).metavar("N")
        .help("every N steps (and at the end, and when stopped by a signal) save the whole state beside the output")
        .action([&](Args a) {
            const std::string v = last(a);
            const auto n = parse_integer<int>(v);
            if (!n || *n <= 0)
                throw Error(ErrorKind::usage, "--checkpoint-every: '" + v + "' is not a number of steps");
            o.checkpoint_every = *n;
        });
    ap.arg("--resume").help("continue from the newest valid checkpoint beside the output")
        .action([&](Args) { o.resume = true; });
    ap.arg("--resume-from").nargs(1).metavar("FILE").help("continue from this checkpoint")
        .action([&](Args a) { o.resume_from = last(a); });
    ap.arg("--skip-bad-frames").help("a corrupt, missing or wrong-size input frame is a warning and no input that step")
        .action([&](Args) { o.skip_bad_frames = true; });
    ap.arg("--skip-existing").help("do not rewrite frames whose output already exists (the run still simulates them)")
        .action([&](Args) { o.skip_existing = true; });
    ap.arg("--no-clobber").help("same as --skip-existing (oiiotool's name)").action([&](Args) { o.skip_existing = true; });
    ap.arg("-d").nargs(1).metavar("TYPE").help("pixel type written, as oiiotool: uint8 uint16 half float (outputDataType)")
        .action([&](Args a) { o.sets.push_back("outputDataType=" + last(a)); });
    ap.arg("--compression").nargs(1).metavar("NAME").help("as oiiotool: zip, zip:9, piz, lzw ... (the compression parameter)")
        .action([&](Args a) { o.sets.push_back("compression=" + last(a)); });
    ap.arg("--progress").nargs(1).metavar("MODE")
        .help("auto: a bar in a terminal, lines in a log; farm: ALF_PROGRESS / Progress: / per-frame lines")
        .action([&](Args a) {
            o.progress = last(a);
            if (o.progress != "auto" && o.progress != "farm")
                throw Error(ErrorKind::usage, "--progress: '" + o.progress + "' is not auto or farm");
        });
    ap.arg("--no-output").help("simulate without rendering or writing frames (for timing)")
        .action([&](Args) { o.no_output = true; });
    ap.arg("-v").help("one line per step: `step 9: deposit image_09.tif`").action([&](Args) { o.verbose = true; });
    ap.arg("-q").help("only warnings and errors").action([&](Args) { o.quiet = true; });
    ap.arg("--help").help("print this help").action([&](Args) { o.help = true; });
    ap.arg("-h").help("same as --help").action([&](Args) { o.help = true; });
    ap.arg("--version").help("print the version").action([&](Args) { o.version = true; });
}

}  // namespace

Options parse_options(int argc, const char** argv)
{
    Options o;
    OIIO::ArgParse ap;
    build(ap, o);
    if (ap.parse_args(argc, argv) < 0)
        throw Error(ErrorKind::usage, ap.geterror() + " (see inkplay --help)");
    if (o.verbose && o.quiet)
        throw Error(ErrorKind::usage, "-v and -q contradict each other");
    return o;
}

void print_help()
{
    Options o;
    OIIO::ArgParse ap;
    build(ap, o);
    ap.print_help();
    std::printf("\nWith no argument, inkplay reads config.txt beside the binary (thesis 4.2.2).\n"
                "Exit codes: 0 ok, 64 usage, 65 corrupt input, 66 missing input, 70 diverged/internal,\n"
                "73 cannot write output, 78 bad config, 130/143 interrupted (SIGINT/SIGTERM).\n");
}

bool looks_like_image(const std::string& arg)
{
    if (arg.find_first_of("#@") != std::string::npos || arg.find("%0") != std::string::npos)
        return true;  // a frame pattern
    // An extension OIIO reads (png, jpg, dpx ...: ask it, not a list of ours).
    const std::string ext = OIIO::Strutil::lower(OIIO::Filesystem::extension(arg, false));
    for (const auto& [format, extensions] : OIIO::get_extension_map())
        for (const auto& e : extensions)
            if (OIIO::Strutil::lower(e) == ext && !ext.empty())
                return true;
    return false;
}

}  // namespace inkplay::cli

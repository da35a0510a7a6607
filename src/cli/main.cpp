/// inkplay: the command-line tool. Parses arguments, builds the Job, runs it, and is
/// the one place where an Error becomes a message and an exit code.

#include "run/cpu_affinity.h"
#include "run/frame_loop.h"
#include "run/interrupt.h"
#include "cli/options.h"
#include "cli/param_listing.h"
#include "common/error.h"
#include "io/sequence.h"
#include "image/plane.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>
#include <OpenImageIO/sysutil.h>

#include <cstdio>
#include <malloc.h>
#include <memory>

#include <tbb/global_control.h>

namespace {

using namespace inkplay;
namespace fs = OIIO::Filesystem;

std::string beside_binary(const std::string& name)
{
    return fs::parent_path(OIIO::Sysutil::this_program_path()) + "/" + name;
}

std::string find_shipped_colorconfig()
{
    for (const char* rel : {"ocio/config.ocio", "../ocio/config.ocio", "../share/inkplay/ocio/config.ocio"}) {
        const std::string p = beside_binary(rel);
        if (fs::exists(p))
            return p;
    }
    return beside_binary("ocio/config.ocio");  // named in the error if missing
}

app::Job make_job(const cli::Options& o)
{
    app::Job job;
    for (const auto& arg : o.positional) {
        std::string& slot = cli::looks_like_image(arg) ? job.input : job.config_file;
        if (!slot.empty())
            throw Error(ErrorKind::usage, "two " + std::string(&slot == &job.input ? "inputs" : "config files")
                                              + " given: '" + slot + "' and '" + arg + "'");
        slot = arg;
    }
    if (o.positional.empty()) {
        // Thesis 4.2.2: no parameter means config.txt in the folder of the binary.
        job.config_file = beside_binary("config.txt");
        if (!fs::exists(job.config_file))
            throw Error(ErrorKind::usage, "no arguments, and no config.txt beside the binary (looked for "
                                              + job.config_file + "); see inkplay --help");
    }
    job.params = config::resolve_params(job.config_file, o.sets);
    job.output = o.output;
    if (!o.frames.empty())
        job.frames = io::parse_frame_range(o.frames);
    if (!o.aov.empty())
        for (auto name : OIIO::Strutil::splitsv(o.aov, ","))
            job.aovs.emplace_back(OIIO::Strutil::strip(name));
    job.colorconfig = o.colorconfig;
    job.write_output = !o.no_output;
    job.skip_existing = o.skip_existing;
    job.farm = o.progress == "farm";
    job.skip_bad_frames = o.skip_bad_frames;
    job.checkpoint_every = o.checkpoint_every;
    job.resume = o.resume;
    job.resume_from = o.resume_from;
    job.shipped_colorconfig = find_shipped_colorconfig();
    return job;
}

void print_error(const Error& e)
{
    std::fflush(stdout);
    if (e.kind() == ErrorKind::config) {
        // Each line is `file:line: key: message`, greppable as it stands.
        std::fprintf(stderr, "%s\n", e.what());
        std::fprintf(stderr, "inkplay: error: bad configuration, nothing was run\n");
    } else {
        std::fprintf(stderr, "inkplay: error: %s\n", e.what());
    }
}

/// What --check finds of the files a config names: an input that does not exist,
/// textures to save in a folder that does not exist (each an error: the run would
/// fail), a grain texture that is missing (a warning: the run falls back to blank
/// paper, and refuses in farm mode).
std::vector<config::Diagnostic> check_files(const config::ParamSet& params)
{
    namespace fs = OIIO::Filesystem;
    std::vector<config::Diagnostic> problems;
    if (const std::string input = params.path("tiff_in"); !input.empty()) {
        try {
            (void)io::parse_input(input);
        } catch (const Error& e) {
            problems.push_back({params.origin("tiff_in"), "tiff_in", e.what()});
        }
    }
    // (Paths given with --set are relative to the output folder, which -o names.)
    auto configured = [&](const char* key) { return params.origin(key) == "--set" ? std::string() : params.path(key); };
    for (const char* key : {"alumTexture", "pinningTexture"}) {
        const std::string path = configured(key), folder = fs::parent_path(path);
        if (!path.empty() && !folder.empty() && !fs::is_directory(folder))
            problems.push_back({params.origin(key), key, folder + ": no such folder to save the texture in"});
    }
    if (const std::string grain = configured("grainTexture"); !grain.empty() && !fs::exists(grain))
        std::fprintf(stderr, "%s: grainTexture: warning: %s: no such file (a run uses blank paper; --progress farm "
                             "refuses)\n", params.origin("grainTexture").c_str(), grain.c_str());
    return problems;
}

int run(int argc, const char** argv, const app::CpuAffinity& affinity)
{
    const cli::Options o = cli::parse_options(argc, argv);
    if (o.help) {
        cli::print_help();
        return 0;
    }
    if (o.version) {
        std::printf("inkplay %s (OpenImageIO %s)\n", INKPLAY_VERSION, OIIO_VERSION_STRING);
        return 0;
    }
    if (o.list_params) {
        cli::print_param_table(stdout);
        return 0;
    }
    if (!o.check.empty()) {
        const config::ParamSet params = config::resolve_params(o.check, o.sets);
        config::throw_if_errors(check_files(params));
        cli::print_resolved(params, stdout);
        std::printf("%s: ok\n", o.check.c_str());
        return 0;
    }
    const app::Job job = make_job(o);
    std::unique_ptr<tbb::global_control> threads;
    if (o.threads > 0) {
        threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, o.threads);
        OIIO::attribute("threads", o.threads);
    }
    app::Reporter reporter(o.quiet ? app::Verbosity::quiet
                                   : o.verbose ? app::Verbosity::verbose : app::Verbosity::normal,
                           o.progress == "farm" ? app::ProgressStyle::farm : app::ProgressStyle::automatic);
    reporter.detail("cpus: " + app::cpu_list(affinity.cpus) + (affinity.note.empty() ? "" : " (" + affinity.note + ")"));
    app::run_job(job, reporter);
    return 0;
}

}  // namespace

int main(int argc, const char** argv)
{
    const app::CpuAffinity affinity = app::restore_cpu_affinity();  // before any thread exists
    // Every frame allocates and frees the same large buffers (pixels, stamp, render,
    // the bands read and written). glibc would give each back to the kernel (munmap,
    // heap trim) and fault it in again, zero page by zero page, next frame: a third of
    // a frame's time at HD. Freed planes are kept apart, by size, for the next frame's
    // planes of that size (in the heap they were split up by small allocations and the
    // heap grew ~25 MB past the live planes at 720x576); the other buffers stay in the
    // heap for the next frame.
    image::keep_freed_planes(size_t(8) << 30);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum: buffers up to 32 MB from the heap
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    try {
        return run(argc, argv, affinity);
    } catch (const Error& e) {
        print_error(e);
        if (e.kind() == ErrorKind::interrupted && app::interrupt_signal() != 0)
            return 128 + app::interrupt_signal();  // 143 for SIGTERM, 130 for SIGINT
        return exit_code(e.kind());
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "inkplay: error: out of memory\n");
        return exit_code(ErrorKind::internal);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "inkplay: error: internal: %s\n", e.what());
        return exit_code(ErrorKind::internal);
    }
}

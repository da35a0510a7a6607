#include "run/cpu_affinity.h"

#include "common/numbers.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <filesystem>
#include <iterator>
#include <sched.h>

namespace inkplay::app {

namespace {

namespace fs = OIIO::Filesystem;
using OIIO::Strutil::splitsv;

std::vector<int> current_cpus()
{
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cpus;
    if (::sched_getaffinity(0, sizeof set, &set) == 0)
        for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
            if (CPU_ISSET(cpu, &set))
                cpus.push_back(cpu);
    return cpus;
}

/// The OpenMP variable that binds threads, e.g. "OMP_PROC_BIND=close"; a listed
/// placement before OMP_PROC_BIND, which only says how to use the places.
std::string binding_variable()
{
    for (const char* name : {"OMP_PLACES", "GOMP_CPU_AFFINITY", "OMP_PROC_BIND"}) {
        const char* value = std::getenv(name);
        if (!value || !*value || (std::string_view(name) == "OMP_PROC_BIND" && OIIO::Strutil::iequals(value, "false")))
            continue;
        return std::string(name) + "=" + value;
    }
    return {};
}

/// Every CPU of libgomp's places: its places are made from the mask the process had
/// before libgomp bound it (omp_get_place_proc_ids, OpenMP 4.5). Empty when libgomp is
/// not loaded.
std::vector<int> openmp_place_cpus()
{
    using NumPlaces = int (*)();
    using PlaceNumProcs = int (*)(int);
    using PlaceProcIds = void (*)(int, int*);
    auto num_places = reinterpret_cast<NumPlaces>(::dlsym(RTLD_DEFAULT, "omp_get_num_places"));
    auto place_num_procs = reinterpret_cast<PlaceNumProcs>(::dlsym(RTLD_DEFAULT, "omp_get_place_num_procs"));
    auto place_proc_ids = reinterpret_cast<PlaceProcIds>(::dlsym(RTLD_DEFAULT, "omp_get_place_proc_ids"));
    std::vector<int> cpus;
    if (!num_places || !place_num_procs || !place_proc_ids)
        return cpus;
    for (int place = 0, places = num_places(); place < places; ++place) {
        std::vector<int> ids(size_t(std::max(0, place_num_procs(place))));
        place_proc_ids(place, ids.data());
        cpus.insert(cpus.end(), ids.begin(), ids.end());
    }
    std::sort(cpus.begin(), cpus.end());
    cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
    return cpus;
}

/// The CPUs of this process's cgroup cpuset (v2 unified, else v1), which bounds any
/// mask; empty when there is none to read. A v2 cgroup without the cpuset controller
/// has no file: its parent's holds.
std::vector<int> cgroup_cpus()
{
    std::string membership;
    if (!fs::read_text_file("/proc/self/cgroup", membership))
        return {};
    for (auto line : splitsv(membership, "\n")) {
        const auto fields = splitsv(line, ":", 3);
        if (fields.size() != 3)
            continue;
        std::string dir;
        const char* file = nullptr;
        if (fields[0] == "0" && fields[1].empty()) {
            dir = "/sys/fs/cgroup" + std::string(fields[2]);
            file = "cpuset.cpus.effective";
        } else if (OIIO::Strutil::contains(fields[1], "cpuset")) {
            dir = "/sys/fs/cgroup/cpuset" + std::string(fields[2]);
            file = "cpuset.effective_cpus";
        } else {
            continue;
        }
        for (; dir.size() >= std::strlen("/sys/fs/cgroup"); dir = fs::parent_path(dir)) {
            std::string text;
            if (fs::read_text_file(dir + "/" + file, text))
                if (auto cpus = parse_cpu_list(std::string(OIIO::Strutil::strip(text))); !cpus.empty())
                    return cpus;
            if (dir == "/sys/fs/cgroup")
                break;
        }
    }
    return {};
}

}  // namespace

std::string cpu_list(const std::vector<int>& cpus)
{
    std::string out;
    for (size_t i = 0; i < cpus.size();) {
        size_t j = i;
        while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1)
            ++j;
        if (!out.empty())
            out += ',';
        out += std::to_string(cpus[i]);
        if (j > i)
            out.append("-").append(std::to_string(cpus[j]));
        i = j + 1;
    }
    return out;
}

std::vector<int> parse_cpu_list(const std::string& text)
{
    std::vector<int> cpus;
    for (auto range : splitsv(text, ",")) {
        const auto ends = splitsv(range, "-");
        if (ends.empty() || ends.size() > 2)
            return {};
        const auto first = parse_integer<int>(ends[0]), last = parse_integer<int>(ends.back());
        if (!first || !last || *first < 0 || *last < *first || *last >= CPU_SETSIZE)
            return {};
        for (int cpu = *first; cpu <= *last; ++cpu)
            cpus.push_back(cpu);
    }
    std::sort(cpus.begin(), cpus.end());
    cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
    return cpus;
}

CpuAffinity restore_cpu_affinity()
{
    CpuAffinity result{current_cpus(), {}};
    const std::string binding = binding_variable();
    if (binding.empty())
        return result;
    // libgomp's default places are the CPUs it found allowed; places the user listed
    // (OMP_PLACES, GOMP_CPU_AFFINITY) say nothing of them, the cgroup's cpuset does.
    const bool listed_places = !OIIO::Strutil::starts_with(binding, "OMP_PROC_BIND=");
    const std::vector<int> places = openmp_place_cpus(), cgroup = cgroup_cpus();
    std::vector<int> given;
    if (listed_places || places.empty())
        given = cgroup.empty() ? places : cgroup;
    else if (cgroup.empty())
        given = places;
    else
        std::set_intersection(places.begin(), places.end(), cgroup.begin(), cgroup.end(), std::back_inserter(given));
    if (given.empty() || given == result.cpus) {
        result.note = binding + " left the process on these";
        return result;
    }
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : given)
        CPU_SET(cpu, &set);
    // Every thread: libraries start theirs before main too (log4cplus's pool, here).
    std::error_code error;
    for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", error))
        if (const auto tid = parse_integer<pid_t>(task.path().filename().string()))
            ::sched_setaffinity(*tid, sizeof set, &set);
    if (::sched_setaffinity(0, sizeof set, &set) != 0) {
        result.note = binding + " bound the process to these; taking back " + cpu_list(given) + " failed";
        return result;
    }
    result.note = "taken back from " + binding + ", which had bound the process to " + cpu_list(result.cpus);
    result.cpus = current_cpus();
    return result;
}

}  // namespace inkplay::app

#pragma once
/// \file cpu_affinity.h
/// The CPUs a run works on. The binaries load libgomp (through a dependency); with
/// OMP_PROC_BIND, OMP_PLACES or GOMP_CPU_AFFINITY in the environment (common on HPC
/// and Slurm nodes) its constructor binds the initial thread to the first OpenMP place
/// before main, and every TBB worker inherits that: `--threads 2` would run on one
/// core. InkPlay uses no OpenMP; it takes back the CPUs the process was given.

#include <string>
#include <vector>

namespace inkplay::app {

struct CpuAffinity {
    std::vector<int> cpus;  ///< the CPUs the process runs on, ascending
    std::string note;       ///< what was done about a binding, or empty
};

/// Called first thing in main, before any thread exists (TBB sizes its pool from the
/// mask it first sees). With an OpenMP binding variable set, the main thread's mask
/// becomes the CPUs libgomp found allowed before it bound (the union of its places),
/// within the cgroup's cpuset; without one, nothing changes.
CpuAffinity restore_cpu_affinity();

/// "0-3,6" for {0,1,2,3,6}.
std::string cpu_list(const std::vector<int>& cpus);
/// The inverse, for the kernel's lists (cpuset.cpus.effective); empty when malformed.
std::vector<int> parse_cpu_list(const std::string& text);

}  // namespace inkplay::app

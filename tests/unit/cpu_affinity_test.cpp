#include "run/cpu_affinity.h"

#include <doctest/doctest.h>

#include <cstdlib>

using inkplay::app::cpu_list;
using inkplay::app::parse_cpu_list;

TEST_CASE("cpu lists read as the kernel writes them (cpuset.cpus.effective)")
{
    CHECK(parse_cpu_list("0-3,6") == std::vector<int>{0, 1, 2, 3, 6});
    CHECK(parse_cpu_list("5") == std::vector<int>{5});
    CHECK(parse_cpu_list("6,0-1,1") == std::vector<int>{0, 1, 6});  // sorted, once each
    for (const char* bad : {"", "3-1", "a", "1-", "-1", "1-2-3", "0,,1", "99999"})
        CHECK_MESSAGE(parse_cpu_list(bad).empty(), bad);
}

TEST_CASE("cpu lists are written in ranges")
{
    CHECK(cpu_list({0, 1, 2, 3, 6}) == "0-3,6");
    CHECK(cpu_list({1}) == "1");
    CHECK(cpu_list({0, 2, 3}) == "0,2-3");
    CHECK(cpu_list({}).empty());
    CHECK(cpu_list(parse_cpu_list("0-63,128-131")) == "0-63,128-131");
}

TEST_CASE("without an OpenMP binding variable the mask is left as it is")
{
    if (std::getenv("OMP_PROC_BIND") || std::getenv("OMP_PLACES") || std::getenv("GOMP_CPU_AFFINITY"))
        return;  // the e2e test (tests/e2e/test_process.py) covers a bound process
    const auto affinity = inkplay::app::restore_cpu_affinity();
    CHECK(!affinity.cpus.empty());
    CHECK(affinity.note.empty());
}

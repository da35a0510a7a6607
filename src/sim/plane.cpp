#include "sim/plane.h"

#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace inkplay::sim {

void* allocate_plane_memory(size_t bytes, size_t alignment)
{
    constexpr size_t huge_page = size_t(2) << 20;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes >= huge_page) {
        // Whole huge pages, 2 MB aligned: the kernel can map each with one page.
        const size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
        void* p = std::aligned_alloc(huge_page, rounded);
        if (!p)
            throw std::bad_alloc();
        ::madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without THP, ordinary pages
        return p;
    }
#endif
    void* p = std::aligned_alloc(alignment, (bytes + alignment - 1) / alignment * alignment);
    if (!p)
        throw std::bad_alloc();
    return p;
}

}  // namespace inkplay::sim

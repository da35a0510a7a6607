#include "sim/paper/paper_blend.h"

#include "common/error.h"
#include "image/parallel.h"
#include "sim/follow/carried_paper.h"
#include "sim/state.h"

#include <cmath>

namespace inkplay::sim {

void blend_papers(State& st, const std::vector<PaperTextures>& papers, const std::vector<PaperLayer>& layers)
{
    const std::array<Plane*, 4> target = {&st.grain, &st.alum, &st.pinning, &st.relief};
    if (st.carried) {
        sample_paper(*st.carried, st.carried->source, target);
    } else {
        if (!st.own_paper)
            throw Error(ErrorKind::internal, "papers per object without the shot's own paper kept");
        const Plane* own[4] = {&st.own_paper->grain, &st.own_paper->alum, &st.own_paper->pinning,
                               &st.own_paper->relief};
        for (int t = 0; t < 4; ++t)
            *target[t] = *own[t];
    }
    PaperTextures sampled;  // an object's paper where the carried paper lies (follow)
    for (const PaperLayer& layer : layers) {
        if (layer.paper < 0 || size_t(layer.paper) >= papers.size() || layer.coverage.width() != st.width()
            || layer.coverage.height() != st.height())
            throw Error(ErrorKind::internal, "a paper layer names no paper of the shot or differs in size");
        const PaperTextures* paper = &papers[size_t(layer.paper)];
        if (st.carried) {
            if (sampled.grain.empty())
                for (Plane* p : {&sampled.grain, &sampled.alum, &sampled.pinning, &sampled.relief})
                    p->allocate(st.width(), st.height());
            sample_paper(*st.carried, *paper, {&sampled.grain, &sampled.alum, &sampled.pinning, &sampled.relief});
            paper = &sampled;
        }
        const Plane* source[4] = {&paper->grain, &paper->alum, &paper->pinning, &paper->relief};
        parallel_for_index(size_t(st.height()), [&](size_t yi) {
            const int y = int(yi);
            const float* c = layer.coverage.row(y);
            for (int t = 0; t < 4; ++t) {
                float* v = target[t]->row(y);
                const float* p = source[t]->row(y);
                // v + c (p - v): v itself at c = 0, and p chosen at c = 1 (exact at both
                // ends, as std::lerp, but branch-free: the row vectorises)
#pragma GCC ivdep
                for (int x = 0; x < st.width(); ++x)
                    v[x] = c[x] >= 1.f ? p[x] : v[x] + c[x] * (p[x] - v[x]);
            }
        });
    }
}

}  // namespace inkplay::sim

#include "sim/plane_sums.h"

#include "sim/step/stream_link.h"

#include <vector>

namespace inkplay::sim {

double mean_of(const Plane& t)
{
    std::vector<double> rows(size_t(t.height()));
    // (each row in row_sum's fixed order: sixteen partial sums in flight, not one chain
    // of dependent additions)
    parallel_for_index(rows.size(), [&](size_t y) { rows[y] = row_sum(t.row(int(y)), t.width()); });
    double sum = 0;
    for (double r : rows)
        sum += r;
    return sum / (double(t.width()) * t.height());
}

}  // namespace inkplay::sim

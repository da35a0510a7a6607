// The generated paper (sim/paper/paper.h): a pure function of the seed, the recipe and the
// size; seamless; the same paper at twice the resolution and twice the density; and
// each part of the recipe doing what it says.

#include "sim/paper/paper.h"
#include "app/ink_params.h"
#include "config/param_set.h"
#include "image/pixels.h"

#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <cstring>
#include <string>
#include <vector>

using namespace inkplay;

namespace {

bool same_bits(const image::Plane& a, const image::Plane& b)
{
    if (a.width() != b.width() || a.height() != b.height())
        return false;
    for (int y = 0; y < a.height(); ++y)
        if (std::memcmp(a.row(y), b.row(y), sizeof(float) * size_t(a.width())) != 0)
            return false;
    return true;
}

std::vector<const image::Plane*> planes(const sim::PaperTextures& p) { return {&p.grain, &p.alum, &p.pinning, &p.relief}; }

double mean(const image::Plane& p)
{
    double total = 0;
    for (int y = 0; y < p.height(); ++y)
        for (int x = 0; x < p.width(); ++x)
            total += p.at(x, y);
    return total / (double(p.width()) * p.height());
}

/// Mean |p(x) - p(x + (dx, dy))| over the sites whose neighbour is on the canvas; with
/// `across_seam`, only the pairs that straddle the canvas' wrap (the last column or
/// row and the first).
double step_difference(const image::Plane& p, int dx, int dy, bool across_seam)
{
    double total = 0;
    int n = 0;
    const int w = p.width(), h = p.height();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int nx = x + dx, ny = y + dy;
            const bool wraps = nx >= w || ny >= h;
            if (wraps != across_seam)
                continue;
            total += std::fabs(p.at(x, y) - p.at(nx % w, ny % h));
            ++n;
        }
    return total / n;
}

/// Correlation of two planes of one size.
double correlation(const image::Plane& a, const image::Plane& b)
{
    const double ma = mean(a), mb = mean(b);
    double ab = 0, aa = 0, bb = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const double u = a.at(x, y) - ma, v = b.at(x, y) - mb;
            ab += u * v, aa += u * u, bb += v * v;
        }
    return ab / std::sqrt(aa * bb);
}

/// `p` averaged over 2 x 2 blocks.
image::Plane halved(const image::Plane& p)
{
    image::Plane out(p.width() / 2, p.height() / 2);
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
            out.at(x, y) = 0.25f * (p.at(2 * x, 2 * y) + p.at(2 * x + 1, 2 * y) + p.at(2 * x, 2 * y + 1)
                                    + p.at(2 * x + 1, 2 * y + 1));
    return out;
}

/// Variance of `p` averaged over blocks of `b` x `b` sites: the formation's scale.
double block_variance(const image::Plane& p, int b)
{
    std::vector<double> means;
    for (int y = 0; y + b <= p.height(); y += b)
        for (int x = 0; x + b <= p.width(); x += b) {
            double s = 0;
            for (int j = 0; j < b; ++j)
                for (int i = 0; i < b; ++i)
                    s += p.at(x + i, y + j);
            means.push_back(s / (b * b));
        }
    double m = 0, v = 0;
    for (double e : means)
        m += e;
    m /= double(means.size());
    for (double e : means)
        v += (e - m) * (e - m);
    return v / double(means.size());
}

}  // namespace

TEST_CASE("the_paper_depends_on_the_seed_recipe_and_size_alone")
{
    const sim::PaperRecipe recipe;
    sim::PaperTextures one;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = sim::generate_paper(130, 70, 5, recipe);
    }
    const sim::PaperTextures again = sim::generate_paper(130, 70, 5, recipe);
    const sim::PaperTextures other = sim::generate_paper(130, 70, 6, recipe);
    for (size_t k = 0; k < 4; ++k) {
        CAPTURE(k);
        CHECK(same_bits(*planes(one)[k], *planes(again)[k]));
        CHECK_FALSE(same_bits(*planes(one)[k], *planes(other)[k]));
        for (int y = 0; y < 70; ++y)
            for (int x = 0; x < 130; ++x)
                REQUIRE((planes(one)[k]->at(x, y) >= 0.f && planes(one)[k]->at(x, y) <= 1.f));
        CHECK(mean(*planes(one)[k]) > 0.01);  // something is there
        CHECK(mean(*planes(one)[k]) < 0.99);  // and it is not a flat fill
    }
}

TEST_CASE("the_paper_is_seamless_at_any_canvas_size")
{
    // 157 x 93: no size of a cell divides it evenly by accident.
    const sim::PaperTextures paper = sim::generate_paper(157, 93, 3, sim::PaperRecipe{});
    for (const image::Plane* p : planes(paper)) {
        // Across the wrap the paper changes no more than from one site to the next.
        const double inside_x = step_difference(*p, 1, 0, false), seam_x = step_difference(*p, 1, 0, true);
        const double inside_y = step_difference(*p, 0, 1, false), seam_y = step_difference(*p, 0, 1, true);
        CHECK(seam_x < 1.5 * inside_x + 0.01);
        CHECK(seam_y < 1.5 * inside_y + 0.01);
    }
}

TEST_CASE("twice_the_resolution_at_twice_the_density_is_the_same_paper")
{
    sim::PaperRecipe hd, twice;
    twice.dpi = 2 * hd.dpi;
    const sim::PaperTextures small = sim::generate_paper(160, 96, 9, hd);
    const sim::PaperTextures large = sim::generate_paper(320, 192, 9, twice);
    const std::string names[] = {"grain", "alum", "pinning", "relief"};
    for (size_t k = 0; k < 4; ++k) {
        const double r = correlation(*planes(small)[k], halved(*planes(large)[k]));
        MESSAGE(names[k] << ": correlation of the paper at 1x and at 2x (halved) " << r);
        CHECK(r > 0.75);
        // and not by chance: another seed does not match
        CHECK(correlation(*planes(small)[k], halved(*planes(sim::generate_paper(320, 192, 10, twice))[k])) < 0.3);
    }
}

TEST_CASE("aligned_fibres_run_along_the_machine_direction")
{
    sim::PaperRecipe aligned;
    aligned.fibre_alignment = 1;
    aligned.machine_direction = 0;
    aligned.floc_strength = 0;
    const image::Plane grain = sim::generate_paper(200, 200, 4, aligned).grain;
    // Along the fibres the grain changes less from site to site than across them.
    const double along = step_difference(grain, 2, 0, false), across = step_difference(grain, 0, 2, false);
    MESSAGE("grain difference at 2 sites: along " << along << ", across " << across);
    CHECK(along < 0.7 * across);
    sim::PaperRecipe any = aligned;
    any.fibre_alignment = 0;
    const image::Plane isotropic = sim::generate_paper(200, 200, 4, any).grain;
    const double ratio = step_difference(isotropic, 2, 0, false) / step_difference(isotropic, 0, 2, false);
    CHECK(ratio > 0.85);
    CHECK(ratio < 1.15);
}

TEST_CASE("flocculation_makes_the_formation_cloudy")
{
    sim::PaperRecipe even, cloudy;
    even.floc_strength = 0;
    cloudy.floc_strength = 1;
    const int block = int(even.floc_size * even.sites_per_mm());  // a floc
    const double v_even = block_variance(sim::generate_paper(256, 256, 2, even).grain, block);
    const double v_cloudy = block_variance(sim::generate_paper(256, 256, 2, cloudy).grain, block);
    MESSAGE("variance of the grain over " << block << "-site blocks: even " << v_even << ", cloudy " << v_cloudy);
    CHECK(v_cloudy > 3 * v_even);
}

TEST_CASE("more_sizing_more_alum_and_a_felt_shapes_the_relief")
{
    sim::PaperRecipe little, much;
    little.alum_density = 0.2f;
    much.alum_density = 4;
    CHECK(mean(sim::generate_paper(128, 128, 1, much).alum) > 5 * mean(sim::generate_paper(128, 128, 1, little).alum));
    little.floc_strength = 0;  // (an even formation: the felt is all that varies at its scale)
    sim::PaperRecipe felt = little;
    felt.felt_size = 1.2f;
    felt.felt_strength = 0.8f;
    // The felt's bumps are larger than a fibre's width: the relief varies at their scale,
    // over the variation of the fibre network's own (curled fibres clump: 0.006).
    const int block = int(2 * felt.felt_size * felt.sites_per_mm());
    const double with_felt = block_variance(sim::generate_paper(256, 256, 1, felt).relief, block);
    const double without = block_variance(sim::generate_paper(256, 256, 1, little).relief, block);
    MESSAGE("variance of the relief over " << block << "-site blocks: felt " << with_felt << ", none " << without);
    CHECK(with_felt > 2 * without);
}

TEST_CASE("a_small_grain_texture_tiles_seamlessly")
{
    image::Plane tile(5, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            tile.at(x, y) = float(x + 10 * y);
    const image::Plane big = image::tile_texture(tile, 12, 7);
    CHECK(big.at(0, 0) == 0.f);
    CHECK(big.at(5, 0) == 0.f);
    CHECK(big.at(7, 4) == tile.at(2, 1));
    CHECK(big.at(11, 6) == tile.at(1, 0));
}

namespace {

/// Contour length over end-to-end distance, minus one; the width at the middle (what
/// a point adds there per site of length); and at the ends, as a share of it.
struct FibreShape {
    double length, curl, width, end_share;
};

FibreShape shape_of(const sim::FibrePath& f)
{
    const size_t n = f.x.size();
    double contour = 0;
    for (size_t i = 1; i < n; ++i)
        contour += std::hypot(double(f.x[i] - f.x[i - 1]), double(f.y[i] - f.y[i - 1]));
    const double ends = std::hypot(double(f.x[n - 1] - f.x[0]), double(f.y[n - 1] - f.y[0]));
    const double spacing = contour / double(n - 1);
    const double middle = f.weight[n / 2] / spacing;
    return {contour, contour / ends - 1.0, middle, 0.5 * (f.weight[0] + f.weight[n - 1]) / spacing / middle};
}

std::vector<FibreShape> shapes(const std::string& preset, const std::vector<std::string>& extra = {})
{
    std::vector<std::string> settings = {"paper=" + preset};
    settings.insert(settings.end(), extra.begin(), extra.end());
    const sim::PaperRecipe recipe = app::paper_recipe(config::resolve_params("", settings));
    std::vector<FibreShape> out;
    for (const sim::FibrePath& f : sim::sample_fibres(1024, 1024, 7, recipe, 600))
        if (f.x.size() >= 8)  // (long enough for its shape to be measured: 2 sites)
            out.push_back(shape_of(f));
    return out;
}

double median_of(std::vector<FibreShape> v, double FibreShape::*field)
{
    std::sort(v.begin(), v.end(), [&](const FibreShape& a, const FibreShape& b) { return a.*field < b.*field; });
    return v[v.size() / 2].*field;
}

}  // namespace

TEST_CASE("fibres are smooth curves with the curl index of pulps, varied widths and tapering ends")
{
    std::map<std::string, std::vector<FibreShape>> of;
    for (const char* preset : {"xuan", "sized-xuan", "cold-press", "hot-press"}) {
        CAPTURE(preset);
        of[preset] = shapes(preset);
        const auto& s = of[preset];
        REQUIRE(s.size() >= 300);
        // Curl index: fibre analysers report about 0.05 to 0.25 for pulps.
        const double curl = median_of(s, &FibreShape::curl);
        CHECK(curl >= 0.03);
        CHECK(curl <= 0.25);
        // Varied widths: log-normal, a coefficient of variation about a third.
        double sum = 0, sum2 = 0;
        for (const auto& f : s) {
            sum += f.width;
            sum2 += f.width * f.width;
        }
        const double m = sum / double(s.size()), cv = std::sqrt(std::max(0.0, sum2 / double(s.size()) - m * m)) / m;
        CHECK(cv >= 0.2);
        CHECK(cv <= 0.6);
        // Tapering ends: the first and last points much thinner than the middle.
        CHECK(median_of(s, &FibreShape::end_share) < 0.3);
        MESSAGE(preset << ": median curl index " << curl << ", length " << median_of(s, &FibreShape::length)
                       << " sites, width cv " << cv << ", ends " << median_of(s, &FibreShape::end_share)
                       << " of the middle");
    }
    // xuan's long bast fibres: longer and straighter than the cotton of watercolour papers
    for (const char* cotton : {"cold-press", "hot-press"}) {
        CAPTURE(cotton);
        CHECK(median_of(of["xuan"], &FibreShape::length) > 2.0 * median_of(of[cotton], &FibreShape::length));
        CHECK(median_of(of["xuan"], &FibreShape::curl) < 0.6 * median_of(of[cotton], &FibreShape::curl));
    }
    // fibreCurl 0: straight
    CHECK(median_of(shapes("xuan", {"fibreCurl=0"}), &FibreShape::curl) < 1e-3);
}

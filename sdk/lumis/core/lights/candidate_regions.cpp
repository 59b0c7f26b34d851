// Sphere mode, step 1: candidate light regions at the working resolution.
#include <lumis/core/lights/detail/detectors.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include <lumis/core/sphere/detail/sphere_neighbourhood.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>

namespace lumis::detail {
namespace {

int findRoot(std::vector<int>& parent, int p)
{
    while (parent[static_cast<std::size_t>(p)] != p) {
        const int grand = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(p)])];
        parent[static_cast<std::size_t>(p)] = grand; // path halving
        p = grand;
    }
    return p;
}

// The peaks that stand out: every pixel above the threshold is visited brightest first and
// joined to its processed neighbours (union-find on the sphere's adjacency). When two bright
// regions meet at a saddle, the lower one's peak survives as a seed only if its excess over the
// background is at least twice the saddle's, i.e. if its half-maximum core is its own; the
// countless maxima of noise and texture on a lit wall die there. `sorted` holds the pixels
// above the threshold, brightest first; `seeds` receives the surviving peaks, brightest first.
// A peak whose region carries less than `min_power` (excess over the background, ∫ dω) is
// dropped too, unless it is clipped (`clip`): a clipped light's power is unknown.
void prominentPeaks(const float* values, const float* mean, const EquirectGrid& grid, double background,
                    double min_power, float clip, const std::vector<int>& sorted, std::vector<int>& parent,
                    std::vector<double>& power, std::vector<int>& seeds)
{
    const int w = grid.width();
    const int h = grid.height();
    parent.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), -1);
    power.resize(parent.size());
    seeds.clear();
    const auto significant = [&](int root) { return power[static_cast<std::size_t>(root)] >= min_power || values[root] >= clip; };
    // A component's root is its brightest pixel (the first visited), so the root is the peak.
    for (const int p : sorted) {
        parent[static_cast<std::size_t>(p)] = p;
        power[static_cast<std::size_t>(p)] = std::max(0.0, mean[p] - background) * grid.solidAngle(p / w);
        const double saddle = values[p] - background;
        forEachSphereNeighbour(p % w, p / w, w, h, [&](int ni, int nj) {
            const int q = nj * w + ni;
            if (parent[static_cast<std::size_t>(q)] < 0)
                return;
            int a = findRoot(parent, q);
            int c = findRoot(parent, p);
            if (a == c)
                return;
            // Keep the brighter peak as the root (ties: the earlier pixel, as in `sorted`).
            if (values[a] < values[c] || (values[a] == values[c] && a > c))
                std::swap(a, c);
            if (c != p && values[c] - background >= 2.0 * saddle && significant(c))
                seeds.push_back(c);
            parent[static_cast<std::size_t>(c)] = a;
            power[static_cast<std::size_t>(a)] += power[static_cast<std::size_t>(c)];
        });
    }
    for (const int p : sorted)
        if (parent[static_cast<std::size_t>(p)] == p && significant(p))
            seeds.push_back(p);
    std::sort(seeds.begin(), seeds.end(), [values](int a, int c) {
        return values[a] > values[c] || (values[a] == values[c] && a < c);
    });
}

} // namespace

void findCandidateRegions(double threshold, double background, double min_power, float clip,
                          int max_candidates, DetectionBuffers& b)
{
    const cv::Mat& peak = b.work.peak_luminance;
    const int w = peak.cols;
    const int h = peak.rows;
    b.candidates.clear();
    b.owner.create(h, w, CV_32S);
    b.owner.setTo(0);

    // Pixels above the threshold, brightest first (ties: lower index first), then the prominent
    // peaks among them. A positive float's bits order like its value, so one integer sort of
    // (value, index) keys does it without chasing pointers.
    b.sort_keys.clear();
    const auto t = static_cast<float>(threshold);
    for (int j = 0; j < h; ++j) {
        const float* row = peak.ptr<float>(j);
        for (int i = 0; i < w; ++i)
            if (row[i] > t)
                b.sort_keys.push_back((std::uint64_t{std::bit_cast<std::uint32_t>(row[i])} << 32) |
                                      (0xFFFFFFFFu - static_cast<std::uint32_t>(j * w + i)));
    }
    std::sort(b.sort_keys.begin(), b.sort_keys.end(), std::greater<>());
    b.bright.resize(b.sort_keys.size());
    for (std::size_t k = 0; k < b.sort_keys.size(); ++k)
        b.bright[k] = static_cast<int>(0xFFFFFFFFu - static_cast<std::uint32_t>(b.sort_keys[k]));
    const auto* values = peak.ptr<float>(0);
    prominentPeaks(values, b.work.mean_luminance.ptr<float>(0), b.work_grid, background, min_power, clip, b.bright,
                   b.stack, b.region_power, b.seeds);

    int* owner = b.owner.ptr<int>(0);
    // The aperture extends past the core by the blur of a block and of the source's pixel filter.
    const double margin = 1.5 * equirect::kPi / h + 2.0 * equirect::kPi / (h * b.work.scale);

    int real_candidates = 0;
    for (const int seed : b.seeds) {
        if (owner[seed] != 0)
            continue;
        // Only real candidates count against the limit: a skirt costs one flood of pixels that
        // are then claimed, so the total work stays bounded by the image size.
        if (real_candidates >= max_candidates)
            break;
        const int id = static_cast<int>(b.candidates.size()) + 1;
        const double seed_value = values[seed];
        const auto level = static_cast<float>(std::max(threshold, background + 0.5 * (seed_value - background)));

        // A seed next to a brighter pixel of an earlier light is not a peak of its own: it is
        // that light's glare or the lit surface around it, beyond its aperture.
        bool skirt = false;
        forEachSphereNeighbour(seed % w, seed / w, w, h, [&](int ni, int nj) {
            const int q = nj * w + ni;
            skirt = skirt || (owner[q] != 0 && values[q] > values[seed]);
        });

        // Grow the core: connected (on the sphere) free pixels above half the seed's peak.
        b.region.clear();
        b.stack.assign(1, seed);
        owner[seed] = id;
        while (!b.stack.empty()) {
            const int p = b.stack.back();
            b.stack.pop_back();
            b.region.push_back(p);
            forEachSphereNeighbour(p % w, p / w, w, h, [&](int ni, int nj) {
                const int q = nj * w + ni;
                if (owner[q] == 0 && values[q] >= level) {
                    owner[q] = id;
                    b.stack.push_back(q);
                }
            });
        }

        // Its centre (excess-radiance weighted, on the sphere) and the radius that holds it.
        glm::dvec3 sum(0.0);
        for (const int p : b.region) {
            const int j = p / w;
            sum += (values[p] - background) * b.work_grid.solidAngle(j) * b.work_grid.direction(p % w, j);
        }
        const double len = glm::length(sum);
        const glm::dvec3 centre = len > 0.0 ? sum / len : b.work_grid.direction(seed % w, seed / w);
        double min_cos = 1.0;
        for (const int p : b.region)
            min_cos = std::min(min_cos, glm::dot(centre, b.work_grid.direction(p % w, p / w)));
        const double aperture = std::acos(std::clamp(min_cos, -1.0, 1.0)) + margin;

        // Claim the aperture's blur (bright, but below the core's level) so that it does not seed
        // new lights; anything at the core's level inside it (another light) stays free.
        sphericalCapSpans(b.work_grid, centre, aperture, b.spans);
        forEachPixel(b.spans, w, [&](int i, int j) {
            const int q = j * w + i;
            if (owner[q] == 0 && values[q] > t && values[q] < level)
                owner[q] = id;
        });
        b.candidates.push_back({centre, aperture, id, skirt});
        real_candidates += skirt ? 0 : 1;
    }
}

} // namespace lumis::detail

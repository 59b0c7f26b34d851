// Sphere mode, step 1: candidate light regions at the working resolution.
#include "core/lights/detectors.hpp"
#include "core/sphere/equirect.hpp"
#include "core/sphere/sphere_neighbourhood.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace lumis::detail {

void findCandidateRegions(double threshold, double background, int max_candidates,
                          DetectionBuffers& b)
{
    const cv::Mat& peak = b.work.peak_luminance;
    const int w = peak.cols;
    const int h = peak.rows;
    b.candidates.clear();
    b.owner.create(h, w, CV_32S);
    b.owner.setTo(0);

    // Seeds: every pixel above the threshold, brightest first.
    b.seeds.clear();
    const auto t = static_cast<float>(threshold);
    for (int j = 0; j < h; ++j) {
        const float* row = peak.ptr<float>(j);
        for (int i = 0; i < w; ++i)
            if (row[i] > t)
                b.seeds.push_back(j * w + i);
    }
    const auto* values = peak.ptr<float>(0);
    std::sort(b.seeds.begin(), b.seeds.end(), [values](int a, int c) {
        return values[a] > values[c] || (values[a] == values[c] && a < c);
    });

    int* owner = b.owner.ptr<int>(0);
    // The aperture extends past the core by the blur of a block and of the source's pixel filter.
    const double margin = 1.5 * equirect::kPi / h + 2.0 * equirect::kPi / (h * b.work.scale);

    for (const int seed : b.seeds) {
        if (owner[seed] != 0)
            continue;
        if (static_cast<int>(b.candidates.size()) >= max_candidates)
            break;
        const int id = static_cast<int>(b.candidates.size()) + 1;
        const double seed_value = values[seed];
        const auto level = static_cast<float>(std::max(threshold, background + 0.5 * (seed_value - background)));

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

        // Claim the aperture's bright pixels so that the light's blur does not seed new lights.
        sphericalCapSpans(b.work_grid, centre, aperture, b.spans);
        forEachPixel(b.spans, w, [&](int i, int j) {
            const int q = j * w + i;
            if (owner[q] == 0 && values[q] > t)
                owner[q] = id;
        });
        b.candidates.push_back({centre, aperture, id});
    }
}

} // namespace lumis::detail

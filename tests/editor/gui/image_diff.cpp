// editor_gui_image_diff ACTUAL REFERENCE MAX_MEAN_ABS_DIFF: the GUI test's screenshot check. Prints
// the mean absolute difference over all channels (0–255) and exits 1 when it exceeds the
// tolerance or the sizes differ, 2 when a file cannot be read.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv)
{
    if (argc != 4) {
        std::fprintf(stderr, "usage: editor_gui_image_diff ACTUAL REFERENCE MAX_MEAN_ABS_DIFF\n");
        return 2;
    }
    const cv::Mat actual = cv::imread(argv[1], cv::IMREAD_COLOR);
    const cv::Mat reference = cv::imread(argv[2], cv::IMREAD_COLOR);
    for (const auto& [image, path] : {std::pair{&actual, argv[1]}, std::pair{&reference, argv[2]}})
        if (image->empty()) {
            std::fprintf(stderr, "editor_gui_image_diff: cannot read '%s' as an image\n", path);
            return 2;
        }
    if (actual.size() != reference.size()) {
        std::fprintf(stderr, "%s is %dx%d but the reference %s is %dx%d\n", argv[1], actual.cols, actual.rows, argv[2],
                     reference.cols, reference.rows);
        return 1;
    }
    const double tolerance = std::strtod(argv[3], nullptr);
    cv::Mat diff;
    cv::absdiff(actual, reference, diff);
    const cv::Scalar per_channel = cv::mean(diff);
    const double mean = (per_channel[0] + per_channel[1] + per_channel[2]) / 3.0;
    std::printf("%s vs %s: mean abs diff %.3f (tolerance %.3f)\n", argv[1], argv[2], mean, tolerance);
    return mean <= tolerance ? 0 : 1;
}

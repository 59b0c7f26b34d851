// `lumis cubemap PANO --size N --out DIR [--cross]`: writes the six cube faces (EXR for HDR input,
// PNG otherwise) and optionally a horizontal cross to look at (docs/environment.md).
#include "cli_args.hpp"
#include "command.hpp"

#include "core/environment/cube_map_builder.hpp"
#include "core/error.hpp"
#include "core/image/image_io.hpp"

#include <opencv2/core.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace lumis::cli {
namespace {

constexpr const char* kCubemapUsage =
    "usage: lumis cubemap PANO --size N --out DIR [--cross]\n"
    "  --size N    face size in pixels (each face is N x N)\n"
    "  --out DIR   folder for px, nx, py, ny, pz, nz (.exr for HDR input, .png otherwise); created if missing\n"
    "  --cross     also write cross.exr/.png: a horizontal cross (+Y above; -X +Z +X -Z; -Y below)\n";

constexpr std::array<const char*, kCubeFaces> kFaceNames = {"px", "nx", "py", "ny", "pz", "nz"};

// Horizontal cross, 4 × 3 faces: cell (column, row) of each face.
constexpr std::array<std::array<int, 2>, kCubeFaces> kCrossCell = {{{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}}};

cv::Mat horizontalCross(const CubeMap& cube)
{
    const int n = cube.size;
    cv::Mat cross(3 * n, 4 * n, CV_32FC3, cv::Scalar::all(0));
    for (int f = 0; f < kCubeFaces; ++f) {
        const auto& cell = kCrossCell[static_cast<std::size_t>(f)];
        cube.faces[static_cast<std::size_t>(f)].copyTo(cross(cv::Rect(cell[0] * n, cell[1] * n, n, n)));
    }
    return cross;
}

} // namespace

int cubemapCommand(std::span<char* const> args)
{
    std::string path, out;
    int size = 0;
    bool cross = false;
    for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string a = args[k];
        if (a == "--help" || a == "-h") {
            std::fputs(kCubemapUsage, stdout);
            return 0;
        } else if (a == "--size") {
            if (k + 1 >= args.size() || !parseWholeNumber(args[++k], size) || size < 1 || size > 8192)
                return usageError("cubemap", "--size needs a face size in pixels (1 to 8192)", kCubemapUsage);
        } else if (a == "--out") {
            if (k + 1 >= args.size())
                return usageError("cubemap", "--out needs a folder", kCubemapUsage);
            out = args[++k];
        } else if (a == "--cross") {
            cross = true;
        } else if (!a.empty() && a[0] == '-') {
            return usageError("cubemap", "unknown option '" + a + "'", kCubemapUsage);
        } else if (path.empty()) {
            path = a;
        } else {
            return usageError("cubemap", "only one panorama, got '" + path + "' and '" + a + "'", kCubemapUsage);
        }
    }
    if (path.empty())
        return usageError("cubemap", "missing the panorama file", kCubemapUsage);
    if (size == 0)
        return usageError("cubemap", "missing --size", kCubemapUsage);
    if (out.empty())
        return usageError("cubemap", "missing --out", kCubemapUsage);

    const Panorama pano = loadPanorama(path);
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec)
        throw Error("cannot create the output folder '" + out + "': " + ec.message());

    CubeMapBuilder builder;
    CubeMap cube;
    builder.build(pano, size, CubeMapFormat::Float, cube);
    const std::string ext = pano.isLowDynamicRange() ? ".png" : ".exr";
    for (int f = 0; f < kCubeFaces; ++f) {
        const std::string file = (std::filesystem::path(out) / (std::string(kFaceNames[static_cast<std::size_t>(f)]) + ext)).string();
        writeLinearImage(file, cube.faces[static_cast<std::size_t>(f)]);
        std::printf("%s\n", file.c_str());
    }
    if (cross) {
        const cv::Mat image = horizontalCross(cube);
        const std::string file = (std::filesystem::path(out) / ("cross" + ext)).string();
        writeLinearImage(file, image);
        std::printf("%s\n", file.c_str());
        if (!pano.isLowDynamicRange()) {
            // An 8-bit preview: the HDR cross scaled so that the map's 99th luminance percentile is white.
            cv::Mat luminance;
            cv::transform(image, luminance, cv::Matx13f(0.2126f, 0.7152f, 0.0722f));
            cv::Mat sorted = luminance.reshape(1, 1).clone();
            cv::sort(sorted, sorted, cv::SORT_ASCENDING);
            const float white = sorted.at<float>(0, static_cast<int>(0.99 * (sorted.cols - 1)));
            const std::string preview = (std::filesystem::path(out) / "cross_preview.png").string();
            writeLinearImage(preview, white > 0.0f ? cv::Mat(image / white) : image);
            std::printf("%s\n", preview.c_str());
        }
    }
    return 0;
}

} // namespace lumis::cli

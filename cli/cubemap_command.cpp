// `lumis cubemap PANO --size N --out DIR [--cross]`: writes the six cube faces (EXR for HDR input,
// PNG otherwise) and optionally a horizontal cross to look at (docs/environment.md).
#include "command.hpp"
#include "outputs.hpp"
#include "progress.hpp"

#include <lumis/core/environment/cube_map_builder.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/io/file_io.hpp>

#include <opencv2/core.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace lumis::cli {
namespace {

struct CubemapArguments {
    std::string path, out;
    int size = 0;
    bool cross = false;
};

static_assert(kMaxCubeFaceSize == 4096, "the --size help text names the face-size limit");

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

int runCubemap(const CubemapArguments& a)
{
    const std::string& path = a.path;
    const std::string& out = a.out;
    const int size = a.size;
    const bool cross = a.cross;
    // The folder is made and checked before any work: a run that cannot write stops here.
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec)
        throw Error("cannot create the output folder '" + out + "': " + ec.message());
    checkWritableOutput((std::filesystem::path(out) / "px.png").string(), {}, "cube face");

    const Panorama pano = loadPanorama(path);
    const std::string ext = pano.isLowDynamicRange() ? ".png" : ".exr";
    const auto fileIn = [&](const std::string& name) { return (std::filesystem::path(out) / name).string(); };
    std::vector<std::string> files;
    for (const char* face : kFaceNames)
        files.push_back(fileIn(face + ext));
    if (cross) {
        files.push_back(fileIn("cross" + ext));
        if (!pano.isLowDynamicRange())
            files.push_back(fileIn("cross_preview.png"));
    }
    OutputPlan plan;
    plan.addInput(path, "the input panorama");
    for (const std::string& file : files) {
        checkWritableOutput(file, {}, "cube face");
        plan.addOutput(file, "the output '" + std::filesystem::path(file).filename().string() + "'");
    }
    plan.checkCollisions();

    TerminalProgress progress("cubemap", true);
    CubeMapBuilder builder;
    CubeMap cube;
    AtomicFileSet set("cube map");
    // One build for all faces (the builder streams the panorama once), then one encode per face.
    progress.show("building the faces (" + std::to_string(size) + "x" + std::to_string(size) + ")");
    builder.build(pano, size, CubeMapFormat::Float, cube);
    for (int f = 0; f < kCubeFaces; ++f) {
        progress.show("encoding face " + std::to_string(f + 1) + "/" + std::to_string(kCubeFaces));
        const auto face = static_cast<std::size_t>(f);
        set.add(files[face], encodeLinearImage(files[face], cube.faces[face]));
    }
    if (cross) {
        progress.show("cross");
        const cv::Mat image = horizontalCross(cube);
        set.add(files[kCubeFaces], encodeLinearImage(files[kCubeFaces], image));
        if (!pano.isLowDynamicRange()) {
            // An 8-bit preview: the HDR cross scaled so that the map's 99th luminance percentile is white.
            cv::Mat luminance;
            cv::transform(image, luminance, cv::Matx13f(0.2126f, 0.7152f, 0.0722f));
            cv::Mat sorted = luminance.reshape(1, 1).clone();
            cv::sort(sorted, sorted, cv::SORT_ASCENDING);
            const float white = sorted.at<float>(0, static_cast<int>(0.99 * (sorted.cols - 1)));
            set.add(files[kCubeFaces + 1], encodeLinearImage(files[kCubeFaces + 1], white > 0.0f ? cv::Mat(image / white) : image));
        }
    }
    progress.show("writing " + std::to_string(files.size()) + " files");
    set.commit();
    progress.done();
    for (const std::string& file : files)
        std::printf("%s\n", file.c_str());
    return 0;
}

} // namespace

RunCommand declareCubemap(CommandOptions& o)
{
    auto a = std::make_shared<CubemapArguments>();
    o.positional("PANO", a->path, "the equirectangular panorama (EXR, HDR, PNG, JPEG)");
    // kMaxCubeFaceSize bounds the memory. Measured peak (1024x512 EXR, all faces and their
    // encoded files held until the set is renamed): 2.2 GB at 2048, 8.5 GB at 4096.
    o.value("--size", "N", "face size in pixels (each face is N x N), 1 to 4096 (about 8.5 GB of memory at 4096)",
            readWhole(a->size, 1, kMaxCubeFaceSize, "needs a face size in pixels (1 to " + std::to_string(kMaxCubeFaceSize) + ")"),
            Given::Required);
    o.text("--out", a->out, "DIR", "folder for px, nx, py, ny, pz, nz (.exr for HDR input, .png otherwise); created if missing",
           Given::Required);
    o.flag("--cross", a->cross, "also write cross.exr/.png: a horizontal cross (+Y above; -X +Z +X -Z; -Y below)");
    o.notes("the files replace the old ones together: a failure leaves the previous set");
    return [a] { return runCubemap(*a); };
}

} // namespace lumis::cli

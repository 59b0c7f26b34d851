// Recordings with ground truth for the `lumis live` end-to-end test (tests/cli/check_live_cli.cmake).
//   live_fixture make DIR    writes DIR/pano.avi (1024×512 MJPEG, 30 fps: a lamp moving across
//                            the seam, a second lamp switched off at frame kOffFrame), the same
//                            room as a THETA S would stream it (DIR/dual.avi, 1280×720 dual
//                            fisheye, DIR/dual_fisheye.yml), DIR/ar.avi
//                            (640×360: an ArUco marker seen by a moving camera),
//                            DIR/intrinsics.yml and DIR/truth.json
//   live_fixture check DIR/truth.json LIVE.jsonl MAX_ERROR_DEG OFF_LATENCY [--expect-pose] [--raw]
//                            reads lumis live's JSON lines and exits 1, saying why, unless the
//                            moving lamp keeps one id with every direction within MAX_ERROR_DEG,
//                            the second lamp is gone within OFF_LATENCY frames of switching off,
//                            no third light ever appears, and (--expect-pose) the marker pose is found.
//                            --raw (unfiltered output): directions and switch-off only, no ids.
#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/tracking/camera_intrinsics.hpp>
#include "support/synthetic_marker.hpp"
#include "support/synthetic_panorama.hpp"

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <string>

namespace {

constexpr int kFrames = 60;
constexpr int kOffFrame = 40;
constexpr double kFps = 30.0;

glm::dvec3 movingLamp(int frame)
{
    // 150° → 230° azimuth (across the seam at 180°), rising from 25° to 45° elevation.
    const double t = static_cast<double>(frame) / (kFrames - 1);
    return lumis::test::directionFromDegrees(150.0 + 80.0 * t, 25.0 + 20.0 * t);
}

const glm::dvec3 kStaticLamp = lumis::test::directionFromDegrees(-60.0, 20.0);

lumis::Panorama panoramaLinear(int frame)
{
    lumis::test::SyntheticScene scene;
    scene.width = 1024;
    scene.background_kind = lumis::test::Background::Noisy;
    scene.background = {0.03, 0.03, 0.035};
    scene.noise_amplitude = 0.1;
    scene.seed = static_cast<std::uint32_t>(frame + 1);
    scene.lights.push_back({movingLamp(frame), 2.5, {0.9, 0.85, 0.7}});
    if (frame < kOffFrame)
        scene.lights.push_back({kStaticLamp, 3.0, {0.6, 0.7, 0.9}});
    return lumis::test::toLowDynamicRange(lumis::test::renderSyntheticPanorama(scene));
}

// Linear RGB float → 8-bit sRGB BGR, for the video writer.
cv::Mat toVideoFrame(const cv::Mat& linear)
{
    cv::Mat bgr8;
    cv::Mat encoded = linear.clone();
    encoded.forEach<cv::Vec3f>([](cv::Vec3f& p, const int*) {
        for (int c = 0; c < 3; ++c)
            p[c] = p[c] <= 0.0031308f ? 12.92f * p[c] : 1.055f * std::pow(p[c], 1.0f / 2.4f) - 0.055f;
    });
    encoded.convertTo(bgr8, CV_8UC3, 255.0);
    cv::cvtColor(bgr8, bgr8, cv::COLOR_RGB2BGR);
    return bgr8;
}

// The AR camera circles the marker at 1 m, 40° above the floor, swinging ±17° in azimuth.
cv::Mat arFrame(int frame)
{
    const double yaw = 0.3 * std::sin(2.0 * M_PI * frame / kFrames), pitch = 40.0 * M_PI / 180.0;
    const glm::dvec3 centre(std::cos(pitch) * std::sin(yaw), -std::cos(pitch) * std::cos(yaw), std::sin(pitch));
    cv::Mat rgb = lumis::test::renderMarkerView(lumis::test::smallArCamera(), lumis::test::lookAt(centre, glm::dvec3(0.0)));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    return bgr;
}

int make(const std::string& dir)
{
    cv::VideoWriter pano(dir + "/pano.avi", cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps, cv::Size(1024, 512));
    cv::VideoWriter dual(dir + "/dual.avi", cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps, cv::Size(1280, 720));
    cv::VideoWriter ar(dir + "/ar.avi", cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps, cv::Size(640, 360));
    if (!pano.isOpened() || !dual.isOpened() || !ar.isOpened()) {
        std::fprintf(stderr, "live_fixture: cannot write the videos in %s\n", dir.c_str());
        return 1;
    }
    pano.set(cv::VIDEOWRITER_PROP_QUALITY, 95);
    nlohmann::json truth = {{"frames", kFrames}, {"off_frame", kOffFrame}, {"fps", kFps}};
    nlohmann::json moving = nlohmann::json::array();
    for (int f = 0; f < kFrames; ++f) {
        const lumis::Panorama linear = panoramaLinear(f);
        pano.write(toVideoFrame(linear.rgb));
        dual.write(toVideoFrame(lumis::renderDualFisheye(linear.rgb, lumis::defaultThetaS(1280, 720), 2)));
        ar.write(arFrame(f));
        const glm::dvec3 d = movingLamp(f);
        moving.push_back({d.x, d.y, d.z});
    }
    truth["moving"] = moving;
    truth["static"] = {kStaticLamp.x, kStaticLamp.y, kStaticLamp.z};
    std::ofstream(dir + "/truth.json") << truth.dump(1) << '\n';
    lumis::writeDualFisheyeCalibration(dir + "/dual_fisheye.yml", lumis::defaultThetaS(1280, 720));
    lumis::writeCameraIntrinsics(dir + "/intrinsics.yml", lumis::test::smallArCamera());
    return 0;
}

glm::dvec3 vec(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

int check(const std::string& truth_path, const std::string& live_path, double max_error_deg, int off_latency, bool expect_pose,
          bool raw)
{
    nlohmann::json truth;
    std::ifstream(truth_path) >> truth;
    const glm::dvec3 static_lamp = vec(truth["static"]);
    std::ifstream in(live_path);
    std::string line;
    int frames = 0, failures = 0, moving_id = -1, static_id = -1, posed = 0;
    std::set<int> ids;
    double worst = 0.0, worst_static = 0.0;
    int static_gone_at = -1;
    while (std::getline(in, line)) {
        const nlohmann::json j = nlohmann::json::parse(line);
        const int f = j["frame"].get<int>();
        const glm::dvec3 moving = vec(truth["moving"][static_cast<std::size_t>(f)]);
        bool saw_static = false;
        for (const auto& l : j["lights"]) {
            const int id = l["id"].get<int>();
            ids.insert(id);
            const glm::dvec3 d = vec(l["direction"]);
            const double to_moving = lumis::test::angleBetweenDeg(d, moving), to_static = lumis::test::angleBetweenDeg(d, static_lamp);
            if (to_moving < to_static) {
                if (moving_id < 0)
                    moving_id = id;
                if (!raw && id != moving_id) {
                    std::fprintf(stderr, "frame %d: the moving lamp has id %d, it had %d\n", f, id, moving_id);
                    ++failures;
                }
                worst = std::max(worst, to_moving);
            } else {
                saw_static = true;
                if (static_id < 0)
                    static_id = id;
                if (!raw && id != static_id) {
                    std::fprintf(stderr, "frame %d: the static lamp has id %d, it had %d\n", f, id, static_id);
                    ++failures;
                }
                worst_static = std::max(worst_static, to_static);
            }
        }
        if (f >= truth["off_frame"].get<int>() && !saw_static && static_gone_at < 0)
            static_gone_at = f;
        if (f >= truth["off_frame"].get<int>() + off_latency && saw_static) {
            std::fprintf(stderr, "frame %d: the switched-off lamp is still reported\n", f);
            ++failures;
        }
        if (j.contains("pose") && j["pose"]["state"] == "tracking")
            ++posed;
        ++frames;
    }
    std::printf("frames %d, light ids %zu, moving lamp worst error %.3f°, static lamp worst %.3f°, static lamp gone at frame %d "
                "(switched off at %d), frames with a pose %d\n",
                frames, ids.size(), worst, worst_static, static_gone_at, truth["off_frame"].get<int>(), posed);
    if (frames != truth["frames"].get<int>()) {
        std::fprintf(stderr, "expected %d frames, got %d\n", truth["frames"].get<int>(), frames);
        ++failures;
    }
    if (!raw && ids.size() != 2) {
        std::fprintf(stderr, "expected 2 light ids, got %zu\n", ids.size());
        ++failures;
    }
    if (worst > max_error_deg || worst_static > max_error_deg) {
        std::fprintf(stderr, "direction error above %.3f°\n", max_error_deg);
        ++failures;
    }
    if (static_gone_at < 0)
        ++failures;
    if (expect_pose && posed < frames - 2) {
        std::fprintf(stderr, "the marker pose was found in only %d of %d frames\n", posed, frames);
        ++failures;
    }
    return failures == 0 ? 0 : 1;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc == 3 && std::string(argv[1]) == "make")
        return make(argv[2]);
    if (argc >= 6 && std::string(argv[1]) == "check") {
        bool expect_pose = false, raw = false;
        for (int k = 6; k < argc; ++k) {
            expect_pose = expect_pose || std::string(argv[k]) == "--expect-pose";
            raw = raw || std::string(argv[k]) == "--raw";
        }
        return check(argv[2], argv[3], std::stod(argv[4]), std::stoi(argv[5]), expect_pose, raw);
    }
    std::fprintf(stderr, "usage: live_fixture make DIR | check TRUTH.json LIVE.jsonl MAX_ERROR_DEG OFF_LATENCY [--expect-pose] [--raw]\n");
    return 2;
}

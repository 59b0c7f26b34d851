// Local samples of the AR frame around an object: the projected region against closed-form corner
// projections, the real AR scene (pose and Blender → lumis axes against the rendered object mask),
// the near plane, the frame edges, frame types, errors, and the per-object rate limit.
#include <lumis/core/environment/local_sample.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

namespace {

const std::string kArDir = std::string(LUMIS_DATA_DIR) + "/ar/";

// 640×480, fx = fy = 500, at (0, −2, 0.5) looking along world +Y, image up = world +Z:
// x_cam = x, y_cam = 0.5 − z, z_cam = y + 2.
lumis::PinholeCamera lookingAlongY()
{
    lumis::PinholeCamera camera;
    camera.fx = camera.fy = 500;
    camera.cx = 319.5;
    camera.cy = 239.5;
    camera.width = 640;
    camera.height = 480;
    camera.rotation = glm::transpose(glm::dmat3(1, 0, 0, 0, 0, -1, 0, 1, 0)); // rows given
    const glm::dvec3 centre{0, -2, 0.5};
    camera.translation = -(camera.rotation * centre);
    return camera;
}

lumis::Aabb box(glm::dvec3 min, glm::dvec3 max) { return lumis::Aabb{min, max}; }

cv::Mat noise(int type, int width = 640, int height = 480)
{
    cv::Mat m(height, width, type);
    cv::randu(m, 0, (CV_MAT_DEPTH(type) == CV_8U) ? 255 : 1);
    return m;
}

// The pixels holding [lo, hi] (pixel c is centred at c), as the sampler defines its region.
cv::Range pixels(double lo, double hi) { return {int(std::floor(lo + 0.5)), int(std::floor(hi + 0.5)) + 1}; }

double maxAbsDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

TEST(LocalSample, RegionIsTheClosedFormProjectionGrownByMarginAndBelow)
{
    const lumis::PinholeCamera camera = lookingAlongY();
    const lumis::Aabb object = box({-0.2, -0.2, 0.0}, {0.2, 0.2, 0.4});
    // Corners: u = 500 x / (y + 2) + 319.5, v = 500 (0.5 − z) / (y + 2) + 239.5, y + 2 ∈ {1.8, 2.2}.
    const double u0 = 319.5 - 500 * 0.2 / 1.8, u1 = 319.5 + 500 * 0.2 / 1.8;
    const double v0 = 239.5 + 500 * 0.1 / 2.2, v1 = 239.5 + 500 * 0.5 / 1.8;
    const cv::Mat frame = noise(CV_32FC3);

    lumis::LocalSampleOptions tight;
    tight.margin = 0;
    tight.below = 0;
    const auto bare = lumis::sampleAroundObject(frame, camera, object, tight);
    ASSERT_TRUE(bare);
    EXPECT_EQ(bare->region, cv::Rect(264, 262, 112, 117)); // the spans below, worked by hand
    EXPECT_EQ(bare->region.x, pixels(u0, u1).start);
    EXPECT_EQ(bare->region.width, pixels(u0, u1).size());
    EXPECT_EQ(bare->region.y, pixels(v0, v1).start);
    EXPECT_EQ(bare->region.height, pixels(v0, v1).size());

    const lumis::LocalSampleOptions grown; // margin 0.25, below 0.5
    const auto sample = lumis::sampleAroundObject(frame, camera, object, grown);
    ASSERT_TRUE(sample);
    const double w = u1 - u0, h = v1 - v0;
    const cv::Range cols = pixels(u0 - 0.25 * w, u1 + 0.25 * w);
    const cv::Range rows = pixels(v0 - 0.25 * h, v1 + 0.25 * h + 0.5 * h);
    EXPECT_EQ(sample->region, cv::Rect(cols.start, rows.start, cols.size(), rows.size()));
    EXPECT_EQ(sample->region, cv::Rect(236, 233, 168, 234));

    ASSERT_EQ(sample->texture.size(), cv::Size(64, 64));
    ASSERT_EQ(sample->texture.type(), CV_32FC3);
    cv::Mat expected;
    cv::resize(frame(sample->region), expected, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
    EXPECT_EQ(maxAbsDiff(sample->texture, expected), 0.0);
    EXPECT_NE(sample->texture.data, frame.data); // a copy, not a view into the frame
}

TEST(LocalSample, SmallRegionsAreEnlargedBilinearly)
{
    const lumis::PinholeCamera camera = lookingAlongY();
    const cv::Mat frame = noise(CV_32FC3);
    const auto sample = lumis::sampleAroundObject(frame, camera, box({-0.05, 6, 0}, {0.05, 6.1, 0.1}));
    ASSERT_TRUE(sample);
    ASSERT_LT(sample->region.width, 64);
    cv::Mat expected;
    cv::resize(frame(sample->region), expected, cv::Size(64, 64), 0, 0, cv::INTER_LINEAR);
    EXPECT_EQ(maxAbsDiff(sample->texture, expected), 0.0);
}

// The rendered AR scene: camera, pose and object from the JSON, converted from Blender's axes.
struct ArScene {
    lumis::PinholeCamera camera;
    lumis::Aabb sphere_box;
    glm::dvec3 centre{0.0};
    cv::Mat background; // linear float RGB
    cv::Mat mask;       // 8-bit coverage
};

glm::dvec3 blenderToLumis(const nlohmann::json& v)
{
    return {-v.at(1).get<double>(), v.at(0).get<double>(), v.at(2).get<double>()};
}

ArScene loadArScene()
{
    std::ifstream in(kArDir + "ar_room_warm_lamp.json");
    if (!in)
        throw std::runtime_error("cannot open " + kArDir + "ar_room_warm_lamp.json");
    const nlohmann::json doc = nlohmann::json::parse(in);
    const nlohmann::json& camera = doc.at("ar_camera");
    const nlohmann::json& k = camera.at("intrinsics");
    ArScene scene;
    scene.camera.fx = k.at("fx_px").get<double>();
    scene.camera.fy = k.at("fy_px").get<double>();
    scene.camera.cx = k.at("cx_px").get<double>();
    scene.camera.cy = k.at("cy_px").get<double>();
    scene.camera.width = k.at("width").get<int>();
    scene.camera.height = k.at("height").get<int>();
    scene.camera.near = k.at("clip_start_m").get<double>();
    glm::dmat3 r_cv; // maps Blender world to camera; glm is column-major: r_cv[col][row]
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
            r_cv[col][row] = camera.at("pose").at("opencv_R_world_to_cam").at(row).at(col).get<double>();
    // C maps Blender → lumis: (x, y, z) → (−y, x, z). x_cam = R_cv x_b + t = R_cv C⁻¹ x_l + t.
    const glm::dmat3 c = glm::transpose(glm::dmat3(0, -1, 0, 1, 0, 0, 0, 0, 1)); // rows given
    scene.camera.rotation = r_cv * glm::inverse(c);
    const nlohmann::json& t = camera.at("pose").at("opencv_t_world_to_cam");
    scene.camera.translation = {t.at(0).get<double>(), t.at(1).get<double>(), t.at(2).get<double>()};

    const nlohmann::json& object = doc.at("virtual_objects").at(0);
    const double radius = object.at("radius_m").get<double>();
    scene.centre = blenderToLumis(object.at("center_world"));
    scene.sphere_box = box(scene.centre - radius, scene.centre + radius);
    scene.background = lumis::readLinearImage(kArDir + "ar_room_warm_lamp_ar_bg.png").rgb;
    scene.mask = cv::imread(kArDir + "ar_room_warm_lamp_ar_mask.png", cv::IMREAD_GRAYSCALE);
    if (scene.mask.empty())
        throw std::runtime_error("cannot read the AR object mask in " + kArDir);
    return scene;
}

TEST(LocalSampleArScene, ProjectedBoxHoldsTheRenderedObjectTightly)
{
    const ArScene scene = loadArScene();
    ASSERT_EQ(scene.background.size(), cv::Size(960, 540));
    const cv::Rect mask_rect = cv::boundingRect(scene.mask);
    ASSERT_GT(mask_rect.area(), 1000);

    // The sphere's centre lands on the middle of its rendered pixels.
    const glm::dvec3 p = scene.camera.rotation * scene.centre + scene.camera.translation;
    ASSERT_GT(p.z, 1.0);
    const cv::Moments m = cv::moments(scene.mask);
    EXPECT_NEAR(scene.camera.fx * p.x / p.z + scene.camera.cx, m.m10 / m.m00, 3.0);
    EXPECT_NEAR(scene.camera.fy * p.y / p.z + scene.camera.cy, m.m01 / m.m00, 6.0); // perspective shifts it

    lumis::LocalSampleOptions tight;
    tight.margin = 0;
    tight.below = 0;
    const auto bare = lumis::sampleAroundObject(scene.background, scene.camera, scene.sphere_box, tight);
    ASSERT_TRUE(bare);
    EXPECT_EQ(bare->region & mask_rect, mask_rect) << bare->region << " vs mask " << mask_rect;
    // Measured 2.02 (188×217 px around a 142×142 px mask). That is the box, not slack: seen 20°
    // off its faces and from 35° above, the sphere's bounding cube is 0.3 (cos 20° + sin 20°) =
    // 1.28× as wide as the sphere and 0.3 cos 35° + 0.385 sin 35° = 1.56× as tall.
    const double ratio = double(bare->region.area()) / double(mask_rect.area());
    EXPECT_LE(ratio, 2.2) << bare->region << " vs mask " << mask_rect;
    EXPECT_GE(ratio, 1.8) << bare->region << " vs mask " << mask_rect;

    // Control: leaving the pose in Blender's axes puts the box somewhere else entirely.
    lumis::PinholeCamera unconverted = scene.camera;
    unconverted.rotation = scene.camera.rotation * glm::transpose(glm::dmat3(0, -1, 0, 1, 0, 0, 0, 0, 1));
    const auto wrong = lumis::sampleAroundObject(scene.background, unconverted, scene.sphere_box, tight);
    EXPECT_TRUE(!wrong || (wrong->region & mask_rect).area() < mask_rect.area() / 2);

    // The default sample reaches under the object, onto the floor in front of its contact point.
    const auto sample = lumis::sampleAroundObject(scene.background, scene.camera, scene.sphere_box);
    ASSERT_TRUE(sample);
    EXPECT_EQ(sample->region & bare->region, bare->region);
    const int bottom = sample->region.y + sample->region.height - 1;
    EXPECT_GT(bottom, mask_rect.y + mask_rect.height - 1 + mask_rect.height / 3);
    const glm::dvec3 pixel{(sample->region.x + sample->region.width / 2 - scene.camera.cx) / scene.camera.fx,
                           (bottom - scene.camera.cy) / scene.camera.fy, 1.0};
    const glm::dvec3 eye = -(glm::transpose(scene.camera.rotation) * scene.camera.translation);
    const glm::dvec3 ray = glm::transpose(scene.camera.rotation) * pixel;
    ASSERT_LT(ray.z, 0.0); // looks down
    const glm::dvec3 floor_hit = eye + (-eye.z / ray.z) * ray;
    EXPECT_LT(glm::length(floor_hit - eye), glm::length(glm::dvec3(scene.centre.x, scene.centre.y, 0) - eye));
    EXPECT_GT(glm::length(floor_hit - glm::dvec3(scene.centre.x, scene.centre.y, 0)), 0.1);
    EXPECT_LT(std::abs(floor_hit.x), 2.5); // inside the room (lumis x = −Blender y)
    EXPECT_LT(std::abs(floor_hit.y), 3.0);
    EXPECT_EQ(sample->texture.size(), cv::Size(64, 64));
    EXPECT_EQ(sample->texture.type(), CV_32FC3);
}

TEST(LocalSample, BehindTheCameraOrOutsideTheFrameGivesNothing)
{
    const lumis::PinholeCamera camera = lookingAlongY();
    const cv::Mat frame = noise(CV_32FC3);
    EXPECT_FALSE(lumis::sampleAroundObject(frame, camera, box({-0.2, -3.2, 0}, {0.2, -2.8, 0.4})));
    // Touching the near plane from behind is still behind.
    EXPECT_FALSE(lumis::sampleAroundObject(frame, camera, box({-0.2, -3, 0}, {0.2, -2 + camera.near, 0.4})));
    EXPECT_FALSE(lumis::sampleAroundObject(frame, camera, box({9.8, -0.2, 0}, {10.2, 0.2, 0.4})));
    EXPECT_FALSE(lumis::sampleAroundObject(frame, camera, box({-0.2, -0.2, 5}, {0.2, 0.2, 5.4})));
}

TEST(LocalSample, BoxStraddlingTheNearPlaneIsClippedNotFlipped)
{
    const lumis::PinholeCamera camera = lookingAlongY();
    const cv::Mat frame = noise(CV_32FC3);
    lumis::LocalSampleOptions tight;
    tight.margin = 0;
    tight.below = 0;
    // Camera at (0, −2, 0.5) above a box from y = −2.5 to −1.5: the far corners (z_cam 0.5) are in
    // front, the near ones behind. Projected through the singularity they would land above the
    // horizon; clipped, the region starts at the far top edge, v = 500·0.1/0.5 + 239.5 = 339.5,
    // and runs under the camera: to the bottom and across the whole width.
    const auto sample = lumis::sampleAroundObject(frame, camera, box({-0.2, -2.5, 0}, {0.2, -1.5, 0.4}), tight);
    ASSERT_TRUE(sample);
    EXPECT_EQ(sample->region, cv::Rect(0, 340, 640, 140));
    EXPECT_TRUE(cv::checkRange(sample->texture));
    // With the default growth it stays inside the frame.
    const auto grown = lumis::sampleAroundObject(frame, camera, box({-0.2, -2.5, 0}, {0.2, -1.5, 0.4}));
    ASSERT_TRUE(grown);
    EXPECT_EQ(grown->region & cv::Rect(0, 0, 640, 480), grown->region);
    EXPECT_TRUE(cv::checkRange(grown->texture));
}

TEST(LocalSample, BoxPartlyOutsideTheFrameIsClamped)
{
    const lumis::PinholeCamera camera = lookingAlongY();
    const cv::Mat frame = noise(CV_32FC3);
    // u from 319.5 + 500·0.8/2.2 ≈ 501.3 to 319.5 + 500·1.6/1.8 ≈ 763.9: past the right edge.
    const double u0 = 319.5 + 500 * 0.8 / 2.2, u1 = 319.5 + 500 * 1.6 / 1.8;
    const auto sample = lumis::sampleAroundObject(frame, camera, box({0.8, -0.2, 0}, {1.6, 0.2, 0.4}));
    ASSERT_TRUE(sample);
    EXPECT_EQ(sample->region.x + sample->region.width, 640);
    EXPECT_EQ(sample->region.x, pixels(u0 - 0.25 * (u1 - u0), u1).start);
    EXPECT_EQ(sample->region.x, 436);
    EXPECT_EQ(sample->texture.size(), cv::Size(64, 64));
}

TEST(LocalSample, KeepsTheFrameType)
{
    const lumis::PinholeCamera camera = lookingAlongY();
    const lumis::Aabb object = box({-0.2, -0.2, 0.0}, {0.2, 0.2, 0.4});
    lumis::LocalSampleOptions options;
    options.size = 32;
    for (const int type : {CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3}) {
        const auto sample = lumis::sampleAroundObject(noise(type), camera, object, options);
        ASSERT_TRUE(sample);
        EXPECT_EQ(sample->texture.type(), type);
        EXPECT_EQ(sample->texture.size(), cv::Size(32, 32));
    }
}

void expectError(const std::function<void()>& call, const std::string& reason)
{
    try {
        call();
        ADD_FAILURE() << "no lumis::Error; expected one about " << reason;
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
}

TEST(LocalSample, BadInputThrowsWithTheReason)
{
    const lumis::PinholeCamera camera = lookingAlongY();
    const lumis::Aabb object = box({-0.2, -0.2, 0.0}, {0.2, 0.2, 0.4});
    const cv::Mat frame = noise(CV_32FC3);
    expectError([&] { lumis::sampleAroundObject(cv::Mat(), camera, object); }, "empty");
    expectError([&] { lumis::sampleAroundObject(noise(CV_32FC3, 320, 240), camera, object); }, "320x240");
    lumis::LocalSampleOptions options;
    options.size = 0;
    expectError([&] { lumis::sampleAroundObject(frame, camera, object, options); }, "size must be positive");
    options = {};
    options.margin = -0.1;
    expectError([&] { lumis::sampleAroundObject(frame, camera, object, options); }, "margin");
    options = {};
    options.below = std::nan("");
    expectError([&] { lumis::sampleAroundObject(frame, camera, object, options); }, "below");
    lumis::PinholeCamera broken = camera;
    broken.rotation[1][2] = std::numeric_limits<double>::infinity();
    expectError([&] { lumis::sampleAroundObject(frame, broken, object); }, "non-finite");
    broken = camera;
    broken.fx = std::nan("");
    expectError([&] { lumis::sampleAroundObject(frame, broken, object); }, "non-finite");
}

// Turns the camera about its own vertical axis, keeping its centre where it is.
void turn(lumis::PinholeCamera& camera, double degrees)
{
    const glm::dvec3 centre = -(glm::transpose(camera.rotation) * camera.translation);
    const double a = degrees * 3.14159265358979323846 / 180.0;
    const glm::dmat3 about_y(std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a));
    camera.rotation = about_y * camera.rotation;
    camera.translation = -(camera.rotation * centre);
}

TEST(LocalSampler, ResamplesOnTheIntervalOrOnMotion)
{
    lumis::LocalSamplerOptions options;
    options.interval = 5;
    lumis::LocalSampler sampler(options);
    lumis::PinholeCamera camera = lookingAlongY();
    lumis::Aabb object = box({-0.2, -0.2, 0.0}, {0.2, 0.2, 0.4});
    const cv::Mat frame = noise(CV_32FC3);

    const lumis::LocalSample* first = sampler.update(7, 0, frame, camera, object);
    ASSERT_NE(first, nullptr);
    for (long long f = 1; f < 21; ++f) {
        const long long before = sampler.samplesTaken();
        const lumis::LocalSample* sample = sampler.update(7, f, frame, camera, object);
        ASSERT_NE(sample, nullptr);
        EXPECT_EQ(sampler.samplesTaken() - before, f % 5 == 0 ? 1 : 0) << "frame " << f;
    }
    EXPECT_EQ(sampler.samplesTaken(), 5); // frames 0, 5, 10, 15, 20

    const lumis::Aabb moved = box(object.min + glm::dvec3(0.05, 0, 0), object.max + glm::dvec3(0.05, 0, 0));
    const lumis::Aabb nudged = box(moved.min + glm::dvec3(0, 0.01, 0), moved.max + glm::dvec3(0, 0.01, 0));
    ASSERT_NE(sampler.update(7, 21, frame, camera, moved), nullptr);
    EXPECT_EQ(sampler.samplesTaken(), 6); // 5 cm: at once
    ASSERT_NE(sampler.update(7, 22, frame, camera, nudged), nullptr);
    EXPECT_EQ(sampler.samplesTaken(), 6); // 1 cm: under the 2 cm threshold

    turn(camera, 3.0);
    ASSERT_NE(sampler.update(7, 23, frame, camera, nudged), nullptr);
    EXPECT_EQ(sampler.samplesTaken(), 7); // 3°: at once
    turn(camera, 1.0);
    ASSERT_NE(sampler.update(7, 24, frame, camera, nudged), nullptr);
    EXPECT_EQ(sampler.samplesTaken(), 7); // 1°: under the 2° threshold

    lumis::PinholeCamera stepped = camera; // the camera centre moves 5 cm
    stepped.translation -= stepped.rotation * glm::dvec3(0.05, 0, 0);
    ASSERT_NE(sampler.update(7, 25, frame, stepped, nudged), nullptr);
    EXPECT_EQ(sampler.samplesTaken(), 8);

    // Another object has its own schedule.
    ASSERT_NE(sampler.update(8, 26, frame, stepped, object), nullptr);
    EXPECT_EQ(sampler.samplesTaken(), 9);
    ASSERT_NE(sampler.update(7, 26, frame, stepped, nudged), nullptr);
    EXPECT_EQ(sampler.samplesTaken(), 9);
}

TEST(LocalSampler, ObjectLeavingTheViewHasNoSampleUntilItComesBack)
{
    lumis::LocalSamplerOptions options;
    options.interval = 100;
    lumis::LocalSampler sampler(options);
    const lumis::PinholeCamera camera = lookingAlongY();
    const lumis::Aabb inside = box({-0.2, -0.2, 0.0}, {0.2, 0.2, 0.4});
    const lumis::Aabb outside = box({9.8, -0.2, 0.0}, {10.2, 0.2, 0.4});
    const cv::Mat frame = noise(CV_32FC3);

    ASSERT_NE(sampler.update(1, 0, frame, camera, inside), nullptr);
    EXPECT_EQ(sampler.update(1, 1, frame, camera, outside), nullptr);
    EXPECT_EQ(sampler.update(1, 2, frame, camera, outside), nullptr);
    EXPECT_EQ(sampler.samplesTaken(), 1);
    const lumis::LocalSample* back = sampler.update(1, 3, frame, camera, inside);
    ASSERT_NE(back, nullptr);
    EXPECT_EQ(sampler.samplesTaken(), 2);
    EXPECT_EQ(back->region, lumis::sampleAroundObject(frame, camera, inside)->region);
}

} // namespace

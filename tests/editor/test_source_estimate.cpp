// The editor's sources (editor/core/source_stream.hpp, source_estimate.hpp): how a recording or a
// camera moves with Play / Step (at most one frame per editor frame, never faster than the
// media's timestamps, a loop at the end, a camera that reconnects), and an estimate that follows
// an image sequence whose light moves from frame to frame.
#include "editor_test_support.hpp"

#include <editor/core/source_estimate.hpp>
#include <editor/core/source_stream.hpp>

#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <opencv2/imgproc.hpp>

#include <deque>

namespace lumis::editor {
namespace {

using test::ScratchFolder;

// A frame whose pixel (0, 0) holds its sequence number, so a test can tell the frames apart.
Frame numberedFrame(long long sequence, double timestamp_s)
{
    Frame frame;
    frame.data = cv::Mat(2, 2, CV_8UC3, cv::Scalar::all(static_cast<double>(sequence % 256)));
    frame.format = PixelFormat::Rgb8;
    frame.width = frame.height = 2;
    frame.sequence = sequence;
    frame.timestamp_s = timestamp_s;
    return frame;
}

// A recording of `count` frames at `rate_hz`, or a camera answering with `statuses` in turn.
class FakeSource : public FrameSource {
public:
    FakeSource(int count, double rate_hz, bool live = false) : count_(count), rate_hz_(rate_hz), live_(live) {}
    std::deque<ReadStatus> statuses; // a camera's answers; Ok gives the next numbered frame
    int throw_at = -1;               // the read that fails as a corrupt file would

    ReadStatus read(Frame& frame, int /*timeout_ms*/) override
    {
        if (reads_++ == throw_at)
            throw Error("fake.avi: frame " + std::to_string(next_) + " cannot be decoded");
        if (live_) {
            if (statuses.empty())
                return ReadStatus::Timeout;
            const ReadStatus status = statuses.front();
            statuses.pop_front();
            if (status == ReadStatus::Ok)
                frame = numberedFrame(next_, static_cast<double>(next_) / rate_hz_), ++next_;
            return status;
        }
        if (next_ >= count_)
            return ReadStatus::EndOfStream;
        frame = numberedFrame(next_, static_cast<double>(next_) / rate_hz_);
        ++next_;
        return ReadStatus::Ok;
    }
    std::string describe() const override { return live_ ? "fake camera" : "fake recording"; }
    bool isLive() const override { return live_; }

private:
    int count_;
    double rate_hz_;
    bool live_;
    int next_ = 0, reads_ = 0;
};

TEST(SourceStream, ARecordingMovesOnlyWhilePlayingAndNeverFasterThanItsRate)
{
    int opened = 0;
    SourceStream stream("fake.avi", [&](const std::string&) {
        ++opened;
        return std::make_unique<FakeSource>(5, 10.0); // 0.1 s between frames
    });
    EXPECT_EQ(stream.kind(), SourceKind::Recording);
    ASSERT_TRUE(stream.hasFrame());
    EXPECT_EQ(stream.frame().sequence, 0);
    // Paused: nothing moves, however much time goes by.
    for (int i = 0; i < 10; ++i)
        EXPECT_FALSE(stream.advance(false, false, 1.0));
    EXPECT_EQ(stream.frame().sequence, 0);
    // Playing at 30 editor frames a second: a 10 Hz recording moves every third frame.
    const double dt = 1.0 / 30.0;
    EXPECT_FALSE(stream.advance(true, false, dt));
    EXPECT_FALSE(stream.advance(true, false, dt));
    EXPECT_TRUE(stream.advance(true, false, dt));
    EXPECT_EQ(stream.frame().sequence, 1);
    // Slow editor frames (one a second): one recording frame each, none skipped.
    EXPECT_TRUE(stream.advance(true, false, 1.0));
    EXPECT_EQ(stream.frame().sequence, 2);
    EXPECT_TRUE(stream.advance(true, false, 1.0));
    EXPECT_EQ(stream.frame().sequence, 3);
    EXPECT_EQ(opened, 1);
    EXPECT_TRUE(stream.problem().empty());
}

TEST(SourceStream, StepShowsTheNextFrameAndARecordingLoopsAtItsEnd)
{
    int opened = 0;
    SourceStream stream("fake.avi", [&](const std::string&) {
        ++opened;
        return std::make_unique<FakeSource>(3, 10.0);
    });
    EXPECT_TRUE(stream.advance(false, true, 0.0));
    EXPECT_EQ(stream.frame().sequence, 1);
    EXPECT_TRUE(stream.advance(false, true, 0.0));
    EXPECT_EQ(stream.frame().sequence, 2);
    // The end: opened again from its first frame.
    EXPECT_TRUE(stream.advance(false, true, 0.0));
    EXPECT_EQ(stream.frame().sequence, 0);
    EXPECT_EQ(stream.loops(), 1);
    EXPECT_EQ(opened, 2);
    EXPECT_EQ(stream.framesShown(), 4);
    // Across the seam, playing keeps the recording's own interval (0.1 s).
    EXPECT_TRUE(stream.advance(false, true, 0.0));
    EXPECT_TRUE(stream.advance(false, true, 0.0));
    EXPECT_FALSE(stream.advance(true, false, 0.05));
    EXPECT_TRUE(stream.advance(true, false, 0.05));
    EXPECT_EQ(stream.frame().sequence, 0);
    EXPECT_EQ(stream.loops(), 2);
}

TEST(SourceStream, AFrameThatCannotBeReadStopsTheRecordingOnItsLastFrame)
{
    SourceStream stream("fake.avi", [](const std::string&) {
        auto source = std::make_unique<FakeSource>(5, 10.0);
        source->throw_at = 2; // the first read is the constructor's, the second read-ahead is fine
        return source;
    });
    EXPECT_TRUE(stream.advance(false, true, 0.0));
    EXPECT_EQ(stream.frame().sequence, 1);
    EXPECT_FALSE(stream.advance(false, true, 0.0));
    EXPECT_EQ(stream.frame().sequence, 1);
    EXPECT_NE(stream.problem().find("fake.avi: frame 2 cannot be decoded"), std::string::npos) << stream.problem();
    EXPECT_NE(stream.problem().find("stopped"), std::string::npos);
    EXPECT_FALSE(stream.advance(true, true, 1.0)); // stays stopped
}

TEST(SourceStream, ACameraThatDisappearsKeepsItsLastFrameWhileItReconnects)
{
    FakeSource* camera = nullptr;
    SourceStream stream("/dev/video9", [&](const std::string&) {
        auto source = std::make_unique<FakeSource>(0, 30.0, true);
        source->statuses = {ReadStatus::Ok};
        camera = source.get();
        return source;
    });
    EXPECT_EQ(stream.kind(), SourceKind::Camera);
    ASSERT_TRUE(stream.hasFrame());
    EXPECT_FALSE(stream.advance(true, false, 0.03)); // nothing new yet (Timeout)
    camera->statuses = {ReadStatus::Ok, ReadStatus::Reconnecting, ReadStatus::Reconnecting, ReadStatus::Ok};
    EXPECT_TRUE(stream.advance(true, false, 0.03));
    EXPECT_EQ(stream.frame().sequence, 1);
    const unsigned before = stream.problemVersion();
    EXPECT_FALSE(stream.advance(true, false, 0.03));
    EXPECT_FALSE(stream.advance(true, false, 0.03));
    EXPECT_EQ(stream.frame().sequence, 1);
    EXPECT_NE(stream.problem().find("fake camera"), std::string::npos) << stream.problem();
    EXPECT_NE(stream.problem().find("reconnecting"), std::string::npos) << stream.problem();
    EXPECT_EQ(stream.problemVersion(), before + 1); // reported once, not once per frame
    EXPECT_TRUE(stream.advance(true, false, 0.03));
    EXPECT_EQ(stream.frame().sequence, 2);
    EXPECT_TRUE(stream.problem().empty());
    // Paused, the camera is not read.
    camera->statuses = {ReadStatus::Ok};
    EXPECT_FALSE(stream.advance(false, false, 0.03));
    EXPECT_EQ(camera->statuses.size(), 1u);
}

TEST(SourceStream, AStillIsReadOnceAndNeverMoves)
{
    ScratchFolder folder;
    writeLinearImage(folder.file("still.png"), cv::Mat(4, 8, CV_32FC3, cv::Scalar(0.5, 0.25, 0.125)));
    SourceStream stream(folder.file("still.png"));
    EXPECT_EQ(stream.kind(), SourceKind::Still);
    EXPECT_FALSE(stream.plays());
    ASSERT_TRUE(stream.hasFrame());
    EXPECT_EQ(stream.frame().width, 8);
    EXPECT_FALSE(stream.advance(true, true, 1.0));
    EXPECT_EQ(stream.framesShown(), 1);
}

TEST(SourceStream, ALocationThatCannotBeOpenedIsNamed)
{
    ScratchFolder folder;
    try {
        SourceStream stream(folder.file("missing.exr"));
        FAIL() << "opened a missing file";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("missing.exr"), std::string::npos) << e.what();
    }
}

// A 512 × 256 panorama: dim grey with one small bright lamp at (azimuth, elevation).
cv::Mat panoramaWithLamp(double azimuth_deg, double elevation_deg)
{
    cv::Mat pano(256, 512, CV_32FC3, cv::Scalar::all(0.05));
    const glm::dvec2 uv = equirect::uvFromDirection(
        equirect::directionFromAngles(equirect::radians(azimuth_deg), equirect::radians(elevation_deg)));
    cv::circle(pano, cv::Point(static_cast<int>(uv.x * 512), static_cast<int>(uv.y * 256)), 3, cv::Scalar::all(400.0), cv::FILLED);
    return pano;
}

// A scene whose 360° source is an image sequence of three frames with the lamp at azimuth −90°,
// 0° and +90°, and whose AR frame is a sequence of two grey levels.
struct MovingLampScene {
    ScratchFolder folder;
    SceneDocument document = test::emptyDocument();
    const double azimuths[3] = {-90.0, 0.0, 90.0};

    MovingLampScene()
    {
        std::filesystem::create_directories(folder.path() / "pano");
        for (int i = 0; i < 3; ++i)
            writeLinearImage(folder.file("pano/" + std::to_string(i) + ".exr"), panoramaWithLamp(azimuths[i], 30.0));
        for (int i = 0; i < 2; ++i)
            writeLinearImage(folder.file("ar_" + std::to_string(i) + ".png"),
                             cv::Mat(480, 640, CV_32FC3, cv::Scalar::all(i == 0 ? 0.2 : 0.6)));
        SceneSettings settings = document.settings();
        settings.camera = test::frontCamera();
        settings.panorama = "pano";       // a folder: its images in name order
        settings.frame = "ar_%d.png";     // a pattern
        settings.estimate.filter_lights = false; // each frame's own detection, no smoothing
        SetSettings set(settings);
        document.apply(set);
        document.setFile(folder.file("scene.json")); // paths resolve against its folder
    }

    // Other sources: `panorama` and `frame` relative to the scene's folder.
    void use(const std::string& panorama, const std::string& frame, const std::string& calibration = "")
    {
        SceneSettings settings = document.settings();
        settings.panorama = panorama;
        settings.frame = frame;
        settings.panorama_calibration = calibration;
        SetSettings set(settings);
        document.apply(set);
    }
};

double strongestAzimuthDeg(const SourceEstimate& estimate)
{
    const std::vector<Light>& lights = estimate.estimate().lights;
    if (lights.empty())
        return std::nan("");
    return equirect::degrees(equirect::azimuthOf(lights.front().direction));
}

TEST(SourceEstimate, StepsThroughAnImageSequenceAndTheLightFollows)
{
    MovingLampScene scene;
    SourceEstimate estimate;
    estimate.load(scene.document);
    ASSERT_TRUE(estimate.error().empty()) << estimate.error();
    ASSERT_TRUE(estimate.hasPanorama());
    EXPECT_TRUE(estimate.plays());
    PipelineDemand demand;
    demand.lights = true;
    ASSERT_TRUE(estimate.update(demand));
    EXPECT_NEAR(strongestAzimuthDeg(estimate), -90.0, 3.0);
    EXPECT_FALSE(estimate.update(demand)); // nothing new: no run
    EXPECT_EQ(estimate.panoramaPreview().cols, 512);
    const cv::Scalar first_grey = cv::mean(estimate.cameraFrame());

    // Paused: nothing moves.
    EXPECT_FALSE(estimate.advance(false, false, 1.0));
    EXPECT_FALSE(estimate.update(demand));

    // Step: the next frame of both; the light moves to the front.
    const unsigned panorama_version = estimate.panoramaVersion();
    EXPECT_TRUE(estimate.advance(false, true, 0.0)); // the AR frame is new
    ASSERT_TRUE(estimate.update(demand));
    EXPECT_NEAR(strongestAzimuthDeg(estimate), 0.0, 3.0);
    EXPECT_NE(estimate.panoramaVersion(), panorama_version);
    EXPECT_GT(cv::mean(estimate.cameraFrame())[0], first_grey[0] + 50) << "the AR frame did not advance";

    estimate.advance(false, true, 0.0);
    ASSERT_TRUE(estimate.update(demand));
    EXPECT_NEAR(strongestAzimuthDeg(estimate), 90.0, 3.0);
    // The AR sequence (two frames) looped back to its first frame.
    EXPECT_NEAR(cv::mean(estimate.cameraFrame())[0], first_grey[0], 0.5);

    // The 360° sequence loops too.
    estimate.advance(false, true, 0.0);
    ASSERT_TRUE(estimate.update(demand));
    EXPECT_NEAR(strongestAzimuthDeg(estimate), -90.0, 3.0);
    EXPECT_EQ(estimate.panoramaSource()->loops(), 1);
}

TEST(SourceEstimate, OtherEstimateSettingsKeepTheSourcesWhereTheyAre)
{
    MovingLampScene scene;
    SourceEstimate estimate;
    estimate.load(scene.document);
    PipelineDemand demand;
    demand.lights = true;
    estimate.advance(false, true, 0.0);
    ASSERT_TRUE(estimate.update(demand));
    ASSERT_NEAR(strongestAzimuthDeg(estimate), 0.0, 3.0);
    // A detection setting changes: the frame shown (the second) is estimated again, the
    // sequence does not restart.
    SceneSettings settings = scene.document.settings();
    settings.estimate.detection_width = 256;
    SetSettings set(settings);
    scene.document.apply(set);
    estimate.load(scene.document);
    ASSERT_TRUE(estimate.update(demand));
    EXPECT_NEAR(strongestAzimuthDeg(estimate), 0.0, 3.0);
    EXPECT_EQ(estimate.panoramaSource()->framesShown(), 2);
    // Another 360° source is opened from its start.
    scene.use("pano/2.exr", "ar_%d.png");
    estimate.load(scene.document);
    ASSERT_TRUE(estimate.update(demand));
    EXPECT_NEAR(strongestAzimuthDeg(estimate), 90.0, 3.0);
}

TEST(SourceEstimate, PlayingPacesTheSequenceAtItsRate)
{
    MovingLampScene scene;
    SourceEstimate estimate;
    estimate.load(scene.document);
    PipelineDemand demand;
    demand.lights = true;
    ASSERT_TRUE(estimate.update(demand));
    // An image sequence plays at 30 Hz: editor frames of 1/60 s move it every other frame.
    EXPECT_FALSE(estimate.advance(true, false, 1.0 / 60));
    EXPECT_FALSE(estimate.update(demand));
    EXPECT_TRUE(estimate.advance(true, false, 1.0 / 60));
    ASSERT_TRUE(estimate.update(demand));
    EXPECT_NEAR(strongestAzimuthDeg(estimate), 0.0, 3.0);
}

TEST(SourceEstimate, AStillSceneRunsThePipelineOnce)
{
    MovingLampScene scene;
    scene.use("pano/1.exr", "ar_0.png");
    SourceEstimate estimate;
    estimate.load(scene.document);
    EXPECT_FALSE(estimate.plays());
    PipelineDemand demand;
    demand.lights = true;
    ASSERT_TRUE(estimate.update(demand));
    EXPECT_NEAR(strongestAzimuthDeg(estimate), 0.0, 3.0);
    EXPECT_FALSE(estimate.advance(true, true, 1.0));
    EXPECT_FALSE(estimate.update(demand));
    // A material that reads the environment asks for more: one more run, for the cube.
    demand.environment = true;
    ASSERT_TRUE(estimate.update(demand));
    ASSERT_NE(estimate.outputs(), nullptr);
    EXPECT_NE(estimate.outputs()->cube_map, nullptr);
    EXPECT_FALSE(estimate.update(demand));
}

TEST(SourceEstimate, AMissingSourceIsReportedAndTheSceneGoesOnWithoutIt)
{
    MovingLampScene scene;
    scene.use("nowhere.exr", "ar_%d.png");
    SourceEstimate estimate;
    estimate.load(scene.document);
    EXPECT_FALSE(estimate.hasPanorama());
    EXPECT_NE(estimate.error().find("360° source"), std::string::npos) << estimate.error();
    EXPECT_NE(estimate.error().find("nowhere.exr"), std::string::npos) << estimate.error();
    EXPECT_FALSE(estimate.update(PipelineDemand{}));
    EXPECT_EQ(estimate.cameraFrame().cols, 640); // the AR frame still plays
    EXPECT_TRUE(estimate.advance(false, true, 0.0));
}

TEST(SourceEstimate, ADualFisheyeSourceIsStitchedWithTheScenesCalibration)
{
    MovingLampScene scene;
    // The lamp at +90° as a THETA S would stream it: two fisheye circles in one 640 × 320 frame.
    const DualFisheyeCalibration calibration = defaultThetaS(640, 320);
    writeDualFisheyeCalibration(scene.folder.file("theta.yml"), calibration);
    writeLinearImage(scene.folder.file("dual.exr"), renderDualFisheye(panoramaWithLamp(90.0, 30.0), calibration));
    scene.use("dual.exr", "ar_%d.png", "theta.yml");
    SourceEstimate estimate;
    estimate.load(scene.document);
    ASSERT_TRUE(estimate.error().empty()) << estimate.error();
    PipelineDemand demand;
    demand.lights = true;
    ASSERT_TRUE(estimate.update(demand));
    EXPECT_NEAR(strongestAzimuthDeg(estimate), 90.0, 3.0);
    // The light panel shows the stitched panorama (2:1), not the two circles.
    EXPECT_EQ(estimate.panoramaPreview().cols, 2 * estimate.panoramaPreview().rows);
}

TEST(SourceEstimate, ADualFisheyeCalibrationThatCannotBeReadIsNamed)
{
    MovingLampScene scene;
    scene.use("pano", "ar_%d.png", "theta.yml"); // no such file
    SourceEstimate estimate;
    estimate.load(scene.document);
    EXPECT_FALSE(estimate.hasPanorama());
    EXPECT_NE(estimate.error().find("theta.yml"), std::string::npos) << estimate.error();
}

} // namespace
} // namespace lumis::editor

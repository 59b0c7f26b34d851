// The V4L2 camera source against a fake device (support/fake_v4l2_device.hpp: format
// negotiation, YUYV and MJPEG streaming, busy, not-a-camera and no-streaming devices, unplug and
// re-plug with backoff, clean shutdown) and against real files that are not cameras, which every
// machine has.
#include <lumis/core/capture/detail/frame_decode.hpp>
#include <lumis/core/capture/v4l2_source.hpp>
#include <lumis/core/error.hpp>
#include "support/fake_v4l2_device.hpp"

#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace {

using lumis::ReadStatus;
using lumis::test::FakeCamera;
using Clock = lumis::V4l2Io::Clock;
using std::chrono::milliseconds;

lumis::SourceOptions options(int width, int height, double rate, bool prefer_mjpeg = true)
{
    lumis::SourceOptions o;
    o.width = width;
    o.height = height;
    o.rate_hz = rate;
    o.prefer_mjpeg = prefer_mjpeg;
    return o;
}

std::string openError(const std::shared_ptr<FakeCamera>& camera, const lumis::SourceOptions& o = {})
{
    try {
        lumis::V4l2Source source("/dev/video7", o, camera);
    } catch (const lumis::Error& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(V4l2Fake, NegotiatesMjpegWhenPreferredAndStreamsWithFourBuffers)
{
    auto camera = std::make_shared<FakeCamera>(FakeCamera::Config{});
    lumis::V4l2Source source("/dev/video7", options(1280, 720, 30), camera);
    EXPECT_EQ(camera->requested_width, 1280u);
    EXPECT_EQ(camera->requested_height, 720u);
    EXPECT_DOUBLE_EQ(camera->requested_rate, 30.0);
    EXPECT_GE(camera->requested_buffers, 4u);
    EXPECT_EQ(camera->mapped, static_cast<int>(camera->requested_buffers));
    EXPECT_TRUE(camera->streaming);
    EXPECT_TRUE(source.isLive());
    EXPECT_EQ(source.describe(), "V4L2 camera '/dev/video7' (Fake Camera): MJPEG 1280x720 at 30 fps");
}

TEST(V4l2Fake, ChoosesYuyvWhenMjpegIsNotPreferredAndTakesWhatIsOffered)
{
    auto both = std::make_shared<FakeCamera>(FakeCamera::Config{});
    EXPECT_TRUE(contains(lumis::V4l2Source("/dev/video7", options(640, 480, 0, false), both).describe(), "YUYV 640x480"));

    FakeCamera::Config mjpeg_only;
    mjpeg_only.formats = {V4L2_PIX_FMT_MJPEG};
    auto a = std::make_shared<FakeCamera>(mjpeg_only);
    EXPECT_TRUE(contains(lumis::V4l2Source("/dev/video7", options(640, 480, 0, false), a).describe(), "MJPEG"));

    FakeCamera::Config yuyv_only;
    yuyv_only.formats = {V4L2_PIX_FMT_YUYV};
    auto b = std::make_shared<FakeCamera>(yuyv_only);
    EXPECT_TRUE(contains(lumis::V4l2Source("/dev/video7", options(640, 480, 0, true), b).describe(), "YUYV"));
}

TEST(V4l2Fake, ReportsWhatTheDriverActuallyNegotiated)
{
    FakeCamera::Config config;
    config.max_width = 640;
    config.max_height = 480;
    config.max_rate = 15;
    auto camera = std::make_shared<FakeCamera>(config);
    lumis::V4l2Source source("/dev/video7", options(1920, 1080, 60, false), camera);
    EXPECT_EQ(source.describe(),
              "V4L2 camera '/dev/video7' (Fake Camera): YUYV 640x480 at 15 fps (asked for 1920x1080 60 fps)");
    lumis::Frame frame;
    ASSERT_EQ(source.read(frame), ReadStatus::Ok);
    EXPECT_EQ(frame.width, 640);
    EXPECT_EQ(frame.height, 480);
}

TEST(V4l2Fake, NoReadableFormatIsAnErrorListingTheOfferedOnes)
{
    FakeCamera::Config config;
    config.formats = {V4L2_PIX_FMT_H264, V4L2_PIX_FMT_GREY};
    auto camera = std::make_shared<FakeCamera>(config);
    const std::string message = openError(camera);
    EXPECT_TRUE(contains(message, "/dev/video7")) << message;
    EXPECT_TRUE(contains(message, "H264, GREY")) << message;
    EXPECT_TRUE(camera->open_fds.empty());
}

TEST(V4l2Fake, StreamsYuyvFramesWithoutRowPadding)
{
    FakeCamera::Config config;
    config.row_padding = 64; // bytesperline > 2 × width, as some drivers align rows
    auto camera = std::make_shared<FakeCamera>(config);
    lumis::V4l2Source source("/dev/video7", options(320, 240, 30, false), camera);
    lumis::Frame frame;
    for (int n = 0; n < 6; ++n) {
        ASSERT_EQ(source.read(frame), ReadStatus::Ok) << n;
        EXPECT_EQ(frame.format, lumis::PixelFormat::Yuyv);
        ASSERT_EQ(frame.data.type(), CV_8UC2);
        ASSERT_EQ(frame.data.size(), cv::Size(320, 240));
        EXPECT_EQ(frame.sequence, n);
        EXPECT_DOUBLE_EQ(frame.timestamp_s, camera->delivered_timestamps[static_cast<std::size_t>(n)]);
        const std::vector<std::uint8_t>& sent = camera->delivered[static_cast<std::size_t>(n)];
        ASSERT_TRUE(frame.data.isContinuous());
        EXPECT_TRUE(std::equal(sent.begin(), sent.end(), frame.data.ptr<std::uint8_t>())) << "frame " << n;
    }
    EXPECT_NEAR(frame.timestamp_s - camera->delivered_timestamps[0], 5 * 0.033, 1e-6);
    cv::Mat rgb;
    EXPECT_NO_THROW(lumis::decodeToRgb8(frame, rgb));
    EXPECT_EQ(rgb.size(), cv::Size(320, 240));
}

TEST(V4l2Fake, StreamsMjpegPayloadsOfBytesusedBytesIntoReusedStorage)
{
    auto camera = std::make_shared<FakeCamera>(FakeCamera::Config{});
    lumis::V4l2Source source("/dev/video7", options(320, 240, 30), camera);
    lumis::Frame frame;
    cv::Mat rgb, expected;
    const std::uint8_t* storage = nullptr;
    for (int n = 0; n < 4; ++n) {
        ASSERT_EQ(source.read(frame), ReadStatus::Ok);
        const std::vector<std::uint8_t>& sent = camera->delivered[static_cast<std::size_t>(n)];
        EXPECT_EQ(frame.format, lumis::PixelFormat::Mjpeg);
        ASSERT_EQ(frame.data.total(), sent.size()) << "frame " << n; // bytesused, not the buffer length
        EXPECT_TRUE(std::equal(sent.begin(), sent.end(), frame.data.ptr<std::uint8_t>()));
        lumis::decodeToRgb8(frame, rgb);
        cv::cvtColor(FakeCamera::picture(320, 240, static_cast<std::uint32_t>(n)), expected, cv::COLOR_BGR2RGB);
        EXPECT_GT(cv::PSNR(rgb, expected), 28.0) << "frame " << n;
        if (n == 0)
            storage = frame.data.datastart;
        EXPECT_EQ(frame.data.datastart, storage) << "payload storage is reused across frame sizes";
    }
    EXPECT_NE(camera->delivered[0].size(), camera->delivered[1].size());
}

TEST(V4l2Fake, TimesOutWhenNoFrameArrives)
{
    FakeCamera::Config config;
    config.deliver = false;
    auto camera = std::make_shared<FakeCamera>(config);
    lumis::V4l2Source source("/dev/video7", options(320, 240, 30), camera);
    lumis::Frame frame;
    const Clock::time_point before = camera->now();
    EXPECT_EQ(source.read(frame, 250), ReadStatus::Timeout);
    EXPECT_EQ(camera->now() - before, milliseconds(250));
    EXPECT_TRUE(frame.data.empty());
}

TEST(V4l2Fake, DamagedBuffersAreDroppedAndTheGapShows)
{
    FakeCamera::Config config;
    config.damaged_sequence = 1;
    auto camera = std::make_shared<FakeCamera>(config);
    lumis::V4l2Source source("/dev/video7", options(320, 240, 30, false), camera);
    lumis::Frame frame;
    ASSERT_EQ(source.read(frame), ReadStatus::Ok);
    EXPECT_EQ(frame.sequence, 0);
    ASSERT_EQ(source.read(frame), ReadStatus::Ok);
    EXPECT_EQ(frame.sequence, 2);
}

TEST(V4l2Fake, BusyDeviceSaysSoAndLeavesNothingOpen)
{
    for (const bool at_open : {false, true}) {
        FakeCamera::Config config;
        (at_open ? config.open_errno : config.set_format_errno) = EBUSY;
        auto camera = std::make_shared<FakeCamera>(config);
        const std::string message = openError(camera);
        EXPECT_TRUE(contains(message, "'/dev/video7' is busy")) << message;
        EXPECT_TRUE(contains(message, "used by another program")) << message;
        EXPECT_TRUE(camera->open_fds.empty());
        EXPECT_EQ(camera->mapped, 0);
    }
}

TEST(V4l2Fake, DeviceThatIsNotV4l2IsNotAVideoCaptureDevice)
{
    FakeCamera::Config config;
    config.is_v4l2 = false; // ENOTTY on VIDIOC_QUERYCAP
    auto camera = std::make_shared<FakeCamera>(config);
    const std::string message = openError(camera);
    EXPECT_TRUE(contains(message, "'/dev/video7' is not a video capture device")) << message;
    EXPECT_TRUE(camera->open_fds.empty());
}

TEST(V4l2Fake, CaptureDeviceWithoutStreamingOrWithoutVideoIsRefused)
{
    FakeCamera::Config read_only;
    read_only.caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
    auto a = std::make_shared<FakeCamera>(read_only);
    const std::string message = openError(a);
    EXPECT_TRUE(contains(message, "is not a video capture device with streaming")) << message;
    EXPECT_TRUE(a->open_fds.empty());

    FakeCamera::Config metadata;
    metadata.caps = V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING;
    auto b = std::make_shared<FakeCamera>(metadata);
    EXPECT_TRUE(contains(openError(b), "metadata")) << openError(b);
}

// Reads until Ok (at most `calls` times), checking that no call blocks past its timeout.
std::vector<ReadStatus> readUntilOk(lumis::V4l2Source& source, FakeCamera& camera, lumis::Frame& frame, int timeout_ms,
                                    int calls)
{
    std::vector<ReadStatus> statuses;
    for (int i = 0; i < calls; ++i) {
        const Clock::time_point before = camera.now();
        statuses.push_back(source.read(frame, timeout_ms));
        EXPECT_LE(camera.now() - before, milliseconds(timeout_ms)) << "call " << i;
        if (statuses.back() == ReadStatus::Ok)
            break;
    }
    return statuses;
}

TEST(V4l2Fake, UnpluggedMidStreamReconnectsWithBackoffAndFramesResume)
{
    FakeCamera::Config config;
    config.unplug_after = 3;   // DQBUF fails with ENODEV after three frames
    config.failed_reopens = 4; // the device node is back on the fifth open
    auto camera = std::make_shared<FakeCamera>(config);
    lumis::V4l2Source source("/dev/video7", options(320, 240, 30, false), camera);
    lumis::Frame frame;
    for (int n = 0; n < 3; ++n)
        ASSERT_EQ(source.read(frame), ReadStatus::Ok);
    EXPECT_EQ(frame.sequence, 2);

    ASSERT_EQ(source.read(frame), ReadStatus::Reconnecting);
    const Clock::time_point lost = camera->now();
    EXPECT_TRUE(camera->open_fds.empty()) << "closed at once";
    EXPECT_EQ(camera->mapped, 0);
    EXPECT_TRUE(contains(source.describe(), "disconnected")) << source.describe();

    const std::vector<ReadStatus> statuses = readUntilOk(source, *camera, frame, 1000, 50);
    ASSERT_EQ(statuses.back(), ReadStatus::Ok);
    EXPECT_TRUE(std::all_of(statuses.begin(), statuses.end() - 1, [](ReadStatus s) { return s == ReadStatus::Reconnecting; }));
    // One open at start, four refused, one that works: 100 ms after the loss, then doubling.
    ASSERT_EQ(camera->open_attempts.size(), 6u);
    const std::vector<milliseconds> expected{milliseconds(100), milliseconds(200), milliseconds(400), milliseconds(800),
                                             milliseconds(1600)};
    Clock::time_point previous = lost;
    for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(camera->open_attempts[i + 1] - previous, expected[i]) << "attempt " << i + 1;
        previous = camera->open_attempts[i + 1];
    }
    EXPECT_GT(frame.sequence, 2) << "numbering goes on after the reconnect";
    EXPECT_EQ(camera->open_fds.size(), 1u);
    EXPECT_EQ(camera->mapped, 4);
    EXPECT_FALSE(contains(source.describe(), "disconnected"));
    const long long resumed = frame.sequence;
    ASSERT_EQ(source.read(frame), ReadStatus::Ok);
    EXPECT_EQ(frame.sequence, resumed + 1);
}

TEST(V4l2Fake, PollErrorAlsoMeansTheDeviceIsGone)
{
    FakeCamera::Config config;
    config.unplug_by_poll_error = true;
    auto camera = std::make_shared<FakeCamera>(config);
    lumis::V4l2Source source("/dev/video7", options(320, 240, 30), camera);
    lumis::Frame frame;
    ASSERT_EQ(source.read(frame), ReadStatus::Ok);
    camera->unplugNow();
    EXPECT_EQ(source.read(frame), ReadStatus::Reconnecting);
    EXPECT_TRUE(camera->open_fds.empty());
    EXPECT_EQ(source.read(frame, 500), ReadStatus::Ok); // back on the first retry, 100 ms later
}

TEST(V4l2Fake, BackoffIsCappedAtFiveSecondsAndReadsKeepTheirTimeout)
{
    FakeCamera::Config config;
    config.unplug_after = 0;
    config.failed_reopens = 9;
    auto camera = std::make_shared<FakeCamera>(config);
    lumis::V4l2Source source("/dev/video7", options(320, 240, 30), camera);
    lumis::Frame frame;
    ASSERT_EQ(source.read(frame), ReadStatus::Reconnecting);
    const std::vector<ReadStatus> statuses = readUntilOk(source, *camera, frame, 300, 200);
    ASSERT_EQ(statuses.back(), ReadStatus::Ok);
    EXPECT_GT(statuses.size(), 50u) << "each read waits at most 300 ms";
    ASSERT_EQ(camera->open_attempts.size(), 11u);
    std::vector<long long> gaps;
    for (std::size_t i = 2; i < camera->open_attempts.size(); ++i)
        gaps.push_back(std::chrono::duration_cast<milliseconds>(camera->open_attempts[i] - camera->open_attempts[i - 1]).count());
    EXPECT_EQ(gaps, (std::vector<long long>{200, 400, 800, 1600, 3200, 5000, 5000, 5000, 5000}));
}

TEST(V4l2Fake, DestructorStopsStreamingAndReleasesEverything)
{
    auto camera = std::make_shared<FakeCamera>(FakeCamera::Config{});
    {
        lumis::V4l2Source source("/dev/video7", options(320, 240, 30), camera);
        lumis::Frame frame;
        ASSERT_EQ(source.read(frame), ReadStatus::Ok);
        EXPECT_EQ(camera->open_fds.size(), 1u);
    }
    EXPECT_EQ(camera->streamoff_calls, 1);
    EXPECT_EQ(camera->mapped, 0);
    EXPECT_TRUE(camera->open_fds.empty());
}

// ---- real files that are not cameras -----------------------------------------------------

std::string realOpenError(const std::string& path)
{
    try {
        lumis::V4l2Source source(path, lumis::SourceOptions{});
    } catch (const lumis::Error& e) {
        return e.what();
    }
    return "";
}

TEST(V4l2Real, MissingDeviceIsAnErrorNamingThePath)
{
    const std::string message = realOpenError("/dev/video_does_not_exist");
    EXPECT_TRUE(contains(message, "'/dev/video_does_not_exist'")) << message;
    EXPECT_TRUE(contains(message, "no such device")) << message;
}

TEST(V4l2Real, DevNullIsNotAVideoCaptureDevice)
{
    const std::string message = realOpenError("/dev/null");
    EXPECT_TRUE(contains(message, "'/dev/null' is not a video capture device")) << message;
}

TEST(V4l2Real, RegularFileAndDirectoryAreNotVideoCaptureDevices)
{
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("lumis_test_v4l2_" + std::to_string(::getpid()) + ".raw");
    std::ofstream(file) << "not a camera";
    const std::string message = realOpenError(file.string());
    std::filesystem::remove(file);
    EXPECT_TRUE(contains(message, "'" + file.string() + "' is not a video capture device")) << message;

    const std::string dir = std::filesystem::temp_directory_path().string();
    EXPECT_TRUE(contains(realOpenError(dir), "'" + dir + "' is not a video capture device")) << realOpenError(dir);
}

} // namespace

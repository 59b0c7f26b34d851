// The V4L2 camera source against a fake device (format negotiation, YUYV and MJPEG streaming,
// busy, not-a-camera and no-streaming devices, unplug and re-plug with backoff, clean shutdown)
// and against real files that are not cameras, which every machine has.
#include "core/capture/frame_decode.hpp"
#include "core/capture/v4l2_source.hpp"
#include "core/error.hpp"

#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <poll.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace {

using lumis::ReadStatus;
using Clock = lumis::V4l2Io::Clock;
using std::chrono::milliseconds;

// A camera in simulated time: frames every 33 ms, the driver's rules for sizes and rates, and
// scripted failures. Everything it was asked is recorded for the assertions.
class FakeCamera final : public lumis::V4l2Io {
public:
    struct Config {
        bool is_v4l2 = true; // false: QUERYCAP fails with ENOTTY
        std::uint32_t caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
        std::vector<std::uint32_t> formats{V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG};
        int open_errno = 0, set_format_errno = 0;
        std::uint32_t max_width = 1280, max_height = 720, max_rate = 30;
        std::uint32_t row_padding = 0;     // bytes after each YUYV row
        bool deliver = true;               // false: no frame ever arrives
        int unplug_after = -1;             // frames delivered before the camera vanishes
        bool unplug_by_poll_error = false; // POLLERR instead of ENODEV from DQBUF
        int failed_reopens = 0;            // opens answered ENOENT before it is back
        long long damaged_sequence = -1;   // this frame comes with V4L2_BUF_FLAG_ERROR
    };

    explicit FakeCamera(Config config) : config_(std::move(config)) {}

    // ---- V4l2Io --------------------------------------------------------------------------
    int open(const std::string&, int) override
    {
        open_attempts.push_back(now_);
        if (config_.open_errno != 0)
            return fail(config_.open_errno);
        if (!plugged_) {
            if (reopen_failures_ < config_.failed_reopens) {
                ++reopen_failures_;
                return fail(ENOENT);
            }
            plugged_ = true;
            frames_this_session_ = 0;
        }
        open_fds.insert(next_fd_);
        return next_fd_++;
    }
    int close(int fd) override
    {
        if (open_fds.erase(fd) == 0)
            return fail(EBADF);
        streaming = false;
        buffers_.clear();
        done_.clear();
        return 0;
    }
    int ioctl(int fd, unsigned long request, void* arg) override;
    void* mmap(std::size_t length, int, std::int64_t offset) override
    {
        const std::size_t index = static_cast<std::size_t>(offset) / kOffsetStep;
        if (index >= buffers_.size() || length != buffers_[index].memory.size()) {
            errno = EINVAL;
            return MAP_FAILED;
        }
        ++mapped;
        return buffers_[index].memory.data();
    }
    int munmap(void*, std::size_t) override
    {
        --mapped;
        return 0;
    }
    int poll(int fd, int timeout_ms) override
    {
        if (!open_fds.count(fd))
            return POLLNVAL;
        if (!plugged_)
            return config_.unplug_by_poll_error ? POLLERR : POLLIN;
        const Clock::time_point limit = now_ + milliseconds(timeout_ms);
        if (!streaming || !config_.deliver || next_frame_ > limit || !hasQueuedBuffer()) {
            now_ = limit;
            return 0;
        }
        now_ = std::max(now_, next_frame_);
        next_frame_ += kFramePeriod;
        captureFrame();
        return POLLIN;
    }
    Clock::time_point now() override { return now_; }
    void sleepUntil(Clock::time_point when) override { now_ = std::max(now_, when); }

    // ---- what the test looks at ----------------------------------------------------------
    static constexpr milliseconds kFramePeriod{33};
    std::set<int> open_fds;
    int mapped = 0, streamoff_calls = 0;
    bool streaming = false;
    std::uint32_t requested_buffers = 0, requested_width = 0, requested_height = 0;
    double requested_rate = 0.0;
    std::vector<Clock::time_point> open_attempts;
    std::vector<std::vector<std::uint8_t>> delivered; // the payloads, in order
    std::vector<double> delivered_timestamps;

    void unplugNow() { plugged_ = false; }
    static std::uint8_t yuyvByte(std::uint32_t sequence, std::uint32_t row, std::uint32_t i)
    {
        return static_cast<std::uint8_t>(sequence * 13 + row * 7 + i);
    }
    static cv::Mat picture(int width, int height, std::uint32_t sequence)
    {
        cv::Mat bgr(height, width, CV_8UC3, cv::Scalar(30, 60, 90));
        cv::circle(bgr, {static_cast<int>(sequence * 7) % width, height / 2}, height / 4, cv::Scalar(250, 200, 20), -1);
        return bgr;
    }

private:
    static constexpr std::size_t kOffsetStep = 1 << 20;
    struct Buffer {
        std::vector<std::uint8_t> memory;
        bool queued = false;
        v4l2_buffer info{};
    };

    static int fail(int error)
    {
        errno = error;
        return -1;
    }
    bool hasQueuedBuffer() const
    {
        return std::any_of(buffers_.begin(), buffers_.end(), [](const Buffer& b) { return b.queued; });
    }
    void captureFrame();

    Config config_;
    Clock::time_point now_ = Clock::time_point{} + std::chrono::seconds(1000);
    Clock::time_point next_frame_{};
    bool plugged_ = true;
    int reopen_failures_ = 0, next_fd_ = 3, frames_this_session_ = 0;
    v4l2_pix_format format_{};
    std::uint32_t rate_ = 30, sequence_ = 0;
    std::vector<Buffer> buffers_;
    std::deque<std::uint32_t> done_;
};

void FakeCamera::captureFrame()
{
    if (frames_this_session_ == config_.unplug_after) {
        plugged_ = false; // the next DQBUF finds it gone
        config_.unplug_after = -1;
        return;
    }
    ++frames_this_session_;
    auto it = std::find_if(buffers_.begin(), buffers_.end(), [](const Buffer& b) { return b.queued; });
    Buffer& b = *it;
    std::vector<std::uint8_t> payload;
    if (format_.pixelformat == V4L2_PIX_FMT_YUYV) {
        std::fill(b.memory.begin(), b.memory.end(), std::uint8_t{0xEE}); // the padding must not leak out
        for (std::uint32_t y = 0; y < format_.height; ++y)
            for (std::uint32_t i = 0; i < format_.width * 2; ++i) {
                b.memory[y * format_.bytesperline + i] = yuyvByte(sequence_, y, i);
                payload.push_back(yuyvByte(sequence_, y, i));
            }
        b.info.bytesused = format_.sizeimage;
    } else {
        std::vector<std::uint8_t> jpeg;
        cv::imencode(".jpg", picture(static_cast<int>(format_.width), static_cast<int>(format_.height), sequence_),
                     jpeg, {cv::IMWRITE_JPEG_QUALITY, sequence_ % 2 ? 60 : 95}); // sizes vary
        std::copy(jpeg.begin(), jpeg.end(), b.memory.begin());
        payload = jpeg;
        b.info.bytesused = static_cast<std::uint32_t>(jpeg.size());
    }
    const auto since_epoch = std::chrono::duration_cast<std::chrono::microseconds>(now_.time_since_epoch()).count();
    b.info.timestamp.tv_sec = since_epoch / 1000000;
    b.info.timestamp.tv_usec = since_epoch % 1000000;
    b.info.sequence = sequence_;
    b.info.flags = sequence_ == config_.damaged_sequence ? V4L2_BUF_FLAG_ERROR : 0u;
    ++sequence_;
    b.queued = false;
    done_.push_back(b.info.index);
    delivered.push_back(payload);
    delivered_timestamps.push_back(static_cast<double>(since_epoch) * 1e-6);
}

int FakeCamera::ioctl(int fd, unsigned long request, void* arg)
{
    if (!open_fds.count(fd))
        return fail(EBADF);
    if (!plugged_)
        return fail(ENODEV);
    switch (request) {
    case VIDIOC_QUERYCAP: {
        if (!config_.is_v4l2)
            return fail(ENOTTY);
        auto* cap = static_cast<v4l2_capability*>(arg);
        *cap = {};
        std::strcpy(reinterpret_cast<char*>(cap->card), "Fake Camera");
        cap->capabilities = config_.caps | V4L2_CAP_DEVICE_CAPS;
        cap->device_caps = config_.caps;
        return 0;
    }
    case VIDIOC_ENUM_FMT: {
        auto* desc = static_cast<v4l2_fmtdesc*>(arg);
        if (desc->index >= config_.formats.size())
            return fail(EINVAL);
        desc->pixelformat = config_.formats[desc->index];
        return 0;
    }
    case VIDIOC_G_FMT:
    case VIDIOC_S_FMT: {
        auto* f = static_cast<v4l2_format*>(arg);
        if (request == VIDIOC_S_FMT) {
            if (config_.set_format_errno != 0)
                return fail(config_.set_format_errno);
            requested_width = f->fmt.pix.width;
            requested_height = f->fmt.pix.height;
            const auto& offered = config_.formats;
            format_.pixelformat = std::find(offered.begin(), offered.end(), f->fmt.pix.pixelformat) != offered.end()
                                      ? f->fmt.pix.pixelformat
                                      : offered.front();
            format_.width = std::min(f->fmt.pix.width, config_.max_width);
            format_.height = std::min(f->fmt.pix.height, config_.max_height);
        } else if (format_.width == 0) {
            format_ = {};
            format_.width = 640;
            format_.height = 480;
            format_.pixelformat = config_.formats.front();
        }
        const bool yuyv = format_.pixelformat == V4L2_PIX_FMT_YUYV;
        format_.bytesperline = yuyv ? format_.width * 2 + config_.row_padding : 0;
        format_.sizeimage = yuyv ? format_.bytesperline * format_.height : format_.width * format_.height * 2 + 4096;
        f->fmt.pix = format_;
        return 0;
    }
    case VIDIOC_G_PARM:
    case VIDIOC_S_PARM: {
        auto* p = static_cast<v4l2_streamparm*>(arg);
        if (request == VIDIOC_S_PARM) {
            const v4l2_fract t = p->parm.capture.timeperframe;
            requested_rate = static_cast<double>(t.denominator) / t.numerator;
            rate_ = std::min(config_.max_rate, static_cast<std::uint32_t>(requested_rate + 0.5));
        }
        p->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
        p->parm.capture.timeperframe = {1, rate_};
        return 0;
    }
    case VIDIOC_REQBUFS: {
        auto* r = static_cast<v4l2_requestbuffers*>(arg);
        requested_buffers = r->count;
        buffers_.assign(r->count, {});
        for (std::uint32_t i = 0; i < r->count; ++i) {
            buffers_[i].memory.assign(format_.sizeimage, 0);
            buffers_[i].info.index = i;
            buffers_[i].info.length = format_.sizeimage;
            buffers_[i].info.m.offset = static_cast<std::uint32_t>(i * kOffsetStep);
        }
        return 0;
    }
    case VIDIOC_QUERYBUF:
    case VIDIOC_QBUF:
    case VIDIOC_DQBUF: {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if (request == VIDIOC_DQBUF) {
            if (done_.empty())
                return fail(EAGAIN);
            *b = buffers_[done_.front()].info;
            done_.pop_front();
            return 0;
        }
        if (b->index >= buffers_.size())
            return fail(EINVAL);
        if (request == VIDIOC_QBUF)
            buffers_[b->index].queued = true;
        *b = buffers_[b->index].info;
        return 0;
    }
    case VIDIOC_STREAMON:
        streaming = true;
        sequence_ = 0;
        next_frame_ = now_ + kFramePeriod;
        return 0;
    case VIDIOC_STREAMOFF:
        ++streamoff_calls;
        streaming = false;
        return 0;
    default: return fail(ENOTTY);
    }
}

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

#pragma once
// A fake V4L2 camera for the V4l2Source tests: the lumis::V4l2Io calls answered as a V4L2
// driver would, in simulated time, with scripted failures (busy, not a camera, no
// streaming, unplugged mid-stream, slow to come back, a damaged buffer).
#include <lumis/core/capture/v4l2_source.hpp>

#include <linux/videodev2.h>
#include <opencv2/core/mat.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace lumis::test {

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
    int open(const std::string&, int) override;
    int close(int fd) override;
    int ioctl(int fd, unsigned long request, void* arg) override;
    void* mmap(std::size_t length, int, std::int64_t offset) override;
    int munmap(void*, std::size_t) override
    {
        --mapped;
        return 0;
    }
    int poll(int fd, int timeout_ms) override;
    Clock::time_point now() override { return now_; }
    void sleepUntil(Clock::time_point when) override { now_ = std::max(now_, when); }

    // ---- what the test looks at ----------------------------------------------------------
    static constexpr std::chrono::milliseconds kFramePeriod{33};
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
    // The BGR picture an MJPEG frame `sequence` encodes: a disc moving across a flat colour.
    static cv::Mat picture(int width, int height, std::uint32_t sequence);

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
    bool hasQueuedBuffer() const;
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

} // namespace lumis::test

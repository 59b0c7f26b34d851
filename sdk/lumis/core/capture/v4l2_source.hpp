#pragma once
// A V4L2 camera (/dev/videoN) as a FrameSource: MJPEG or YUYV negotiated at the requested size
// and rate, mmap streaming, and a camera that is unplugged mid-stream reopened with backoff
// instead of an error. The system calls sit behind V4l2Io so that tests can drive a fake device.
#include <lumis/core/capture/frame_source.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lumis {

// The calls V4l2Source makes, with the system's conventions: -1 (MAP_FAILED for mmap) and errno
// on failure. The default, systemV4l2Io(), goes through libv4l2 (v4l2_open, v4l2_ioctl, ...).
class V4l2Io {
public:
    using Clock = std::chrono::steady_clock;
    virtual ~V4l2Io() = default;
    virtual int open(const std::string& path, int flags) = 0;
    virtual int close(int fd) = 0;
    virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
    // mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, offset).
    virtual void* mmap(std::size_t length, int fd, std::int64_t offset) = 0;
    virtual int munmap(void* address, std::size_t length) = 0;
    // Waits for POLLIN on `fd`: the returned events (> 0), 0 on timeout, -1 with errno.
    virtual int poll(int fd, int timeout_ms) = 0;
    // The clock the reconnect backoff runs on (a fake device runs it in simulated time).
    virtual Clock::time_point now() { return Clock::now(); }
    virtual void sleepUntil(Clock::time_point when);
};

std::shared_ptr<V4l2Io> systemV4l2Io();

class V4l2Source : public FrameSource {
public:
    // Opens and starts streaming `path`; throws lumis::Error naming it when it does not exist, is
    // busy, is not a streaming video capture device, or offers no format lumis decodes.
    V4l2Source(std::string path, const SourceOptions& options);
    V4l2Source(std::string path, const SourceOptions& options, std::shared_ptr<V4l2Io> io);
    ~V4l2Source() override;
    V4l2Source(const V4l2Source&) = delete;
    V4l2Source& operator=(const V4l2Source&) = delete;

    // Ok, Timeout, or Reconnecting while the device is gone (each call then waits at most
    // `timeout_ms`, retrying the open 100 ms after the loss, doubling up to every 5 s).
    // `frame.sequence` is the driver's, kept increasing across reconnects.
    ReadStatus read(Frame& frame, int timeout_ms = 1000) override;
    std::string describe() const override;
    bool isLive() const override { return true; }

    static constexpr std::chrono::milliseconds kFirstRetryDelay{100};
    static constexpr std::chrono::milliseconds kMaxRetryDelay{5000};
    static constexpr int kBufferCount = 4;

private:
    struct Mapping {
        void* address = nullptr;
        std::size_t length = 0;
    };

    void openDevice();                       // throws lumis::Error; leaves nothing open on failure
    void closeDevice() noexcept;
    void negotiateFormat();
    void startStreaming();
    ReadStatus readStreaming(Frame& frame, V4l2Io::Clock::time_point deadline);
    ReadStatus loseDevice(const std::string& why);
    int xioctl(unsigned long request, void* arg);
    [[noreturn]] void fail(const std::string& what, int error) const;

    std::string path_;
    SourceOptions options_;
    std::shared_ptr<V4l2Io> io_;
    int fd_ = -1;
    bool streaming_ = false;
    std::vector<Mapping> buffers_;

    // What was negotiated.
    std::string card_;
    std::uint32_t fourcc_ = 0;
    PixelFormat format_ = PixelFormat::Yuyv;
    bool converted_ = false; // libv4l2 converts from the camera's own format (costs CPU)
    int width_ = 0, height_ = 0;
    std::size_t bytes_per_line_ = 0, image_size_ = 0;
    double rate_hz_ = 0.0;

    // Sequence numbers: the driver's, unwrapped from 32 bits and offset after a reconnect.
    long long sequence_ = -1, sequence_base_ = 0;
    std::uint32_t last_raw_sequence_ = 0;
    bool have_raw_sequence_ = false;

    // Reconnecting.
    bool lost_ = false;
    std::string lost_reason_;
    std::chrono::milliseconds retry_delay_{kFirstRetryDelay};
    V4l2Io::Clock::time_point next_attempt_{};
};

} // namespace lumis

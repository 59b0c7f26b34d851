// How the camera is driven: QUERYCAP → ENUM_FMT → S_FMT / S_PARM → REQBUFS + QUERYBUF + mmap +
// QBUF → STREAMON; each read polls, dequeues one buffer, copies its payload into the Frame and
// queues the buffer again. A poll error or a failed DQBUF means the camera went away: everything
// is closed and later reads reopen it on a doubling delay, never blocking past their timeout.
#include <lumis/core/capture/v4l2_source.hpp>

#include <lumis/core/error.hpp>

#include <libv4l2.h>
#include <linux/videodev2.h>

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <thread>
#include <utility>

namespace lumis {
namespace {

using Clock = V4l2Io::Clock;

std::string errorText(int error) { return std::system_category().message(error); }

std::string fourccText(std::uint32_t fourcc)
{
    std::string text;
    for (int i = 0; i < 4; ++i) {
        const char c = static_cast<char>((fourcc >> (8 * i)) & 0xFF);
        text += (c >= 32 && c < 127) ? c : '?';
    }
    return text;
}

std::string rateText(double hz)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.4g fps", hz);
    return text;
}

// The formats lumis reads, in the order tried. RGB24 is last: libv4l2 offers it for cameras whose
// own formats it converts (at a CPU cost), so such a camera still works.
std::array<std::uint32_t, 4> formatPreference(bool prefer_mjpeg)
{
    if (prefer_mjpeg)
        return {V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_JPEG, V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_RGB24};
    return {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_JPEG, V4L2_PIX_FMT_RGB24};
}

bool toPixelFormat(std::uint32_t fourcc, PixelFormat& format)
{
    switch (fourcc) {
    case V4L2_PIX_FMT_MJPEG:
    case V4L2_PIX_FMT_JPEG: format = PixelFormat::Mjpeg; return true;
    case V4L2_PIX_FMT_YUYV: format = PixelFormat::Yuyv; return true;
    case V4L2_PIX_FMT_RGB24: format = PixelFormat::Rgb8; return true;
    default: return false;
    }
}

// Points `data` at a copy of n bytes, as a 1 × n view of a 1 × capacity row that later frames
// reuse: MJPEG frames change size every frame and must not reallocate every frame.
void assignBytes(cv::Mat& data, const std::uint8_t* bytes, std::size_t n, std::size_t capacity)
{
    bool reuse = false;
    if (!data.empty() && data.type() == CV_8UC1 && data.rows == 1) {
        cv::Size whole;
        cv::Point offset;
        data.locateROI(whole, offset);
        reuse = whole.height == 1 && offset.x == 0 && static_cast<std::size_t>(whole.width) >= n;
    }
    if (reuse)
        data.adjustROI(0, 0, 0, static_cast<int>(n) - data.cols);
    else
        data = cv::Mat(1, static_cast<int>(std::max(n, capacity)), CV_8UC1).colRange(0, static_cast<int>(n));
    std::memcpy(data.data, bytes, n);
}

// The real device, through libv4l2.
class LibV4l2Io final : public V4l2Io {
public:
    int open(const std::string& path, int flags) override
    {
        const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
        if (fd < 0)
            return -1;
        // Screen out files that are not V4L2 devices with a plain QUERYCAP first: v4l2_fd_open
        // would reject them too, but with complaints printed on stderr.
        v4l2_capability cap{};
        int r = 0;
        do
            r = ::ioctl(fd, VIDIOC_QUERYCAP, &cap);
        while (r < 0 && errno == EINTR);
        if (r < 0 || v4l2_fd_open(fd, 0) < 0) {
            const int error = errno;
            ::close(fd);
            errno = error;
            return -1;
        }
        return fd;
    }
    int close(int fd) override { return v4l2_close(fd); }
    int ioctl(int fd, unsigned long request, void* arg) override { return v4l2_ioctl(fd, request, arg); }
    void* mmap(std::size_t length, int fd, std::int64_t offset) override
    {
        return v4l2_mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, offset);
    }
    int munmap(void* address, std::size_t length) override { return v4l2_munmap(address, length); }
    int poll(int fd, int timeout_ms) override
    {
        pollfd p{fd, POLLIN, 0};
        const int r = ::poll(&p, 1, timeout_ms);
        return r > 0 ? p.revents : r;
    }
};

} // namespace

void V4l2Io::sleepUntil(Clock::time_point when) { std::this_thread::sleep_until(when); }

std::shared_ptr<V4l2Io> systemV4l2Io() { return std::make_shared<LibV4l2Io>(); }

V4l2Source::V4l2Source(std::string path, const SourceOptions& options)
    : V4l2Source(std::move(path), options, systemV4l2Io())
{
}

V4l2Source::V4l2Source(std::string path, const SourceOptions& options, std::shared_ptr<V4l2Io> io)
    : path_(std::move(path)), options_(options), io_(std::move(io))
{
    if (!io_)
        throw Error("camera '" + path_ + "': no device I/O given");
    openDevice();
}

V4l2Source::~V4l2Source() { closeDevice(); }

int V4l2Source::xioctl(unsigned long request, void* arg)
{
    int r = 0;
    do
        r = io_->ioctl(fd_, request, arg);
    while (r < 0 && errno == EINTR);
    return r;
}

void V4l2Source::fail(const std::string& what, int error) const
{
    if (error == EBUSY)
        throw Error("camera '" + path_ + "' is busy: the device is used by another program (" + what +
                    " returned EBUSY)");
    if (error == ENOSPC) // uvcvideo's answer at STREAMON when the USB bus cannot carry the stream
        throw Error("camera '" + path_ + "': " + what + " failed: not enough USB bandwidth for " +
                    fourccText(fourcc_) + " " + std::to_string(width_) + "x" + std::to_string(height_) +
                    " (try MJPEG, a smaller size or lower rate, or another USB port)");
    throw Error("camera '" + path_ + "': " + what + " failed: " + errorText(error));
}

void V4l2Source::openDevice()
{
    closeDevice();
    fd_ = io_->open(path_, O_RDWR | O_NONBLOCK);
    if (fd_ < 0) {
        const int error = errno;
        fd_ = -1;
        const std::string where = "cannot open camera '" + path_ + "': ";
        switch (error) {
        case ENOENT: throw Error(where + "no such device (is the camera plugged in?)");
        case ENODEV:
        case ENXIO: throw Error(where + "the device is not present (unplugged?)");
        case EACCES:
        case EPERM: throw Error(where + "permission denied (is the user in the 'video' group?)");
        case ENOTTY:
        case EINVAL: throw Error("'" + path_ + "' is not a video capture device (not a V4L2 device)");
        case EISDIR: throw Error("'" + path_ + "' is not a video capture device (it is a directory)");
        default: fail("open", error);
        }
    }
    try {
        v4l2_capability cap{};
        if (xioctl(VIDIOC_QUERYCAP, &cap) < 0) {
            const int error = errno;
            if (error == ENOTTY || error == EINVAL)
                throw Error("'" + path_ + "' is not a video capture device (not a V4L2 device)");
            fail("VIDIOC_QUERYCAP", error);
        }
        const char* card = reinterpret_cast<const char*>(cap.card);
        card_.assign(card, strnlen(card, sizeof cap.card));
        const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
        if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) {
            const char* what = (caps & V4L2_CAP_VIDEO_CAPTURE_MPLANE) ? "it is multi-planar, which lumis does not read"
                               : (caps & V4L2_CAP_META_CAPTURE)
                                   ? "it is a metadata node; the picture is on another /dev/video node"
                                   : "it captures no video";
            throw Error("'" + path_ + "' ('" + card_ + "') is not a video capture device: " + what);
        }
        if (!(caps & V4L2_CAP_STREAMING))
            throw Error("'" + path_ + "' ('" + card_ +
                        "') is not a video capture device with streaming I/O (the driver offers no mmap streaming)");
        negotiateFormat();
        startStreaming();
    } catch (...) {
        closeDevice();
        throw;
    }
}

void V4l2Source::negotiateFormat()
{
    std::vector<std::uint32_t> offered, emulated;
    for (std::uint32_t index = 0; index < 256; ++index) {
        v4l2_fmtdesc desc{};
        desc.index = index;
        desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        if (xioctl(VIDIOC_ENUM_FMT, &desc) < 0) {
            if (errno == EINVAL)
                break;
            fail("VIDIOC_ENUM_FMT", errno);
        }
        offered.push_back(desc.pixelformat);
        if (desc.flags & V4L2_FMT_FLAG_EMULATED)
            emulated.push_back(desc.pixelformat);
    }
    std::uint32_t chosen = 0;
    for (std::uint32_t candidate : formatPreference(options_.prefer_mjpeg)) {
        if (std::find(offered.begin(), offered.end(), candidate) != offered.end()) {
            chosen = candidate;
            break;
        }
    }
    if (chosen == 0) {
        std::string list;
        for (std::uint32_t f : offered)
            list += (list.empty() ? "" : ", ") + fourccText(f);
        throw Error("camera '" + path_ + "' ('" + card_ +
                    "') offers none of the formats lumis reads (MJPEG, YUYV, RGB24); it offers: " +
                    (list.empty() ? "nothing" : list));
    }

    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(VIDIOC_G_FMT, &fmt) < 0)
        fail("VIDIOC_G_FMT", errno);
    if (options_.width > 0)
        fmt.fmt.pix.width = static_cast<std::uint32_t>(options_.width);
    if (options_.height > 0)
        fmt.fmt.pix.height = static_cast<std::uint32_t>(options_.height);
    fmt.fmt.pix.pixelformat = chosen;
    fmt.fmt.pix.field = V4L2_FIELD_ANY;
    fmt.fmt.pix.bytesperline = 0;
    fmt.fmt.pix.sizeimage = 0;
    if (xioctl(VIDIOC_S_FMT, &fmt) < 0)
        fail("VIDIOC_S_FMT (" + fourccText(chosen) + ")", errno);
    fourcc_ = fmt.fmt.pix.pixelformat;
    converted_ = std::find(emulated.begin(), emulated.end(), fourcc_) != emulated.end();
    if (!toPixelFormat(fourcc_, format_))
        throw Error("camera '" + path_ + "': asked for " + fourccText(chosen) + ", the driver chose " +
                    fourccText(fourcc_) + ", which lumis does not read");
    width_ = static_cast<int>(fmt.fmt.pix.width);
    height_ = static_cast<int>(fmt.fmt.pix.height);
    if (width_ <= 0 || height_ <= 0 || width_ > 1 << 15 || height_ > 1 << 15)
        throw Error("camera '" + path_ + "': the driver negotiated a frame size of " + std::to_string(width_) + "x" +
                    std::to_string(height_));
    const std::size_t pixel_bytes = format_ == PixelFormat::Yuyv ? 2 : format_ == PixelFormat::Rgb8 ? 3 : 0;
    bytes_per_line_ = std::max<std::size_t>(fmt.fmt.pix.bytesperline, pixel_bytes * static_cast<std::size_t>(width_));
    image_size_ = std::max<std::size_t>(fmt.fmt.pix.sizeimage, bytes_per_line_ * static_cast<std::size_t>(height_));

    // The rate: asked for when the driver takes one, then read back, since drivers round it.
    rate_hz_ = 0.0;
    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    const bool has_parm = xioctl(VIDIOC_G_PARM, &parm) == 0;
    if (options_.rate_hz > 0.0 && has_parm && (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME)) {
        parm.parm.capture.timeperframe.numerator = 1000;
        parm.parm.capture.timeperframe.denominator =
            static_cast<std::uint32_t>(std::clamp(std::lround(options_.rate_hz * 1000.0), 1L, 1000000000L));
        if (xioctl(VIDIOC_S_PARM, &parm) < 0) {
            if (errno == EBUSY)
                fail("VIDIOC_S_PARM", errno);
            // Otherwise the camera keeps its own rate; describe() says which.
        }
        parm = {};
        parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        xioctl(VIDIOC_G_PARM, &parm);
    }
    const v4l2_fract& period = parm.parm.capture.timeperframe;
    if (has_parm && period.numerator > 0 && period.denominator > 0)
        rate_hz_ = static_cast<double>(period.denominator) / static_cast<double>(period.numerator);
}

void V4l2Source::startStreaming()
{
    v4l2_requestbuffers request{};
    request.count = kBufferCount;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    if (xioctl(VIDIOC_REQBUFS, &request) < 0) {
        if (errno == EINVAL)
            throw Error("'" + path_ + "' ('" + card_ + "') is not a video capture device with mmap streaming");
        fail("VIDIOC_REQBUFS", errno);
    }
    if (request.count < 2)
        throw Error("camera '" + path_ + "': the driver gave " + std::to_string(request.count) +
                    " capture buffer(s), at least 2 are needed (out of memory?)");
    buffers_.reserve(request.count);
    for (std::uint32_t i = 0; i < request.count; ++i) {
        v4l2_buffer buf{};
        buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buf.memory = V4L2_MEMORY_MMAP;
        buf.index = i;
        if (xioctl(VIDIOC_QUERYBUF, &buf) < 0)
            fail("VIDIOC_QUERYBUF", errno);
        void* address = io_->mmap(buf.length, fd_, buf.m.offset);
        if (address == MAP_FAILED || address == nullptr)
            fail("mmap of capture buffer " + std::to_string(i), errno);
        buffers_.push_back({address, buf.length});
    }
    for (std::uint32_t i = 0; i < request.count; ++i) {
        v4l2_buffer buf{};
        buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buf.memory = V4L2_MEMORY_MMAP;
        buf.index = i;
        if (xioctl(VIDIOC_QBUF, &buf) < 0)
            fail("VIDIOC_QBUF", errno);
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(VIDIOC_STREAMON, &type) < 0)
        fail("VIDIOC_STREAMON", errno);
    streaming_ = true;
}

void V4l2Source::closeDevice() noexcept
{
    if (fd_ < 0)
        return;
    if (streaming_) {
        int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        xioctl(VIDIOC_STREAMOFF, &type); // fails on an unplugged camera; nothing to do about it
        streaming_ = false;
    }
    for (const Mapping& m : buffers_)
        io_->munmap(m.address, m.length);
    buffers_.clear();
    io_->close(fd_);
    fd_ = -1;
}

ReadStatus V4l2Source::loseDevice(const std::string& why)
{
    closeDevice();
    lost_ = true;
    lost_reason_ = why;
    retry_delay_ = kFirstRetryDelay;
    next_attempt_ = io_->now() + retry_delay_;
    return ReadStatus::Reconnecting;
}

ReadStatus V4l2Source::read(Frame& frame, int timeout_ms)
{
    const Clock::time_point deadline = io_->now() + std::chrono::milliseconds(std::max(timeout_ms, 0));
    if (lost_) {
        if (next_attempt_ > deadline) {
            io_->sleepUntil(deadline);
            return ReadStatus::Reconnecting;
        }
        io_->sleepUntil(next_attempt_);
        try {
            openDevice();
        } catch (const Error& e) {
            lost_reason_ = e.what();
            retry_delay_ = std::min(retry_delay_ * 2, std::chrono::milliseconds(kMaxRetryDelay));
            next_attempt_ = io_->now() + retry_delay_;
            return ReadStatus::Reconnecting;
        }
        lost_ = false;
        lost_reason_.clear();
        have_raw_sequence_ = false; // the driver counts from 0 again
        sequence_base_ = sequence_ + 1;
    }
    return readStreaming(frame, deadline);
}

ReadStatus V4l2Source::readStreaming(Frame& frame, Clock::time_point deadline)
{
    for (;;) {
        const Clock::time_point now = io_->now();
        const int wait_ms =
            now >= deadline
                ? 0
                : static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(deadline - now).count());
        const int events = io_->poll(fd_, wait_ms);
        if (events < 0) {
            if (errno == EINTR)
                continue;
            return loseDevice("poll failed: " + errorText(errno));
        }
        if (events == 0)
            return ReadStatus::Timeout;
        if (events & (POLLERR | POLLHUP | POLLNVAL))
            return loseDevice("the device reported an error (unplugged?)");

        v4l2_buffer buf{};
        buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buf.memory = V4L2_MEMORY_MMAP;
        if (xioctl(VIDIOC_DQBUF, &buf) < 0) {
            if (errno != EAGAIN)
                return loseDevice("VIDIOC_DQBUF failed: " + errorText(errno));
            if (wait_ms == 0)
                return ReadStatus::Timeout;
            continue;
        }

        // Buffers the driver flags as damaged, and short raw frames, are dropped (the sequence
        // number shows the gap); the buffer goes back to the driver either way.
        bool usable = buf.index < buffers_.size() && !(buf.flags & V4L2_BUF_FLAG_ERROR) && buf.bytesused > 0;
        if (usable) {
            const auto* bytes = static_cast<const std::uint8_t*>(buffers_[buf.index].address);
            const std::size_t used = std::min<std::size_t>(buf.bytesused, buffers_[buf.index].length);
            if (format_ == PixelFormat::Mjpeg) {
                assignBytes(frame.data, bytes, used, image_size_);
            } else {
                const std::size_t row_bytes = (format_ == PixelFormat::Yuyv ? 2u : 3u) * static_cast<std::size_t>(width_);
                usable = bytes_per_line_ * static_cast<std::size_t>(height_ - 1) + row_bytes <= used;
                if (usable) {
                    frame.data.create(height_, width_, format_ == PixelFormat::Yuyv ? CV_8UC2 : CV_8UC3);
                    for (int y = 0; y < height_; ++y)
                        std::memcpy(frame.data.ptr(y), bytes + bytes_per_line_ * static_cast<std::size_t>(y), row_bytes);
                }
            }
        }
        if (usable) {
            frame.format = format_;
            frame.width = width_;
            frame.height = height_;
            frame.timestamp_s =
                static_cast<double>(buf.timestamp.tv_sec) + static_cast<double>(buf.timestamp.tv_usec) * 1e-6;
            if (!have_raw_sequence_) {
                sequence_ = sequence_base_ + buf.sequence;
            } else {
                std::uint32_t step = buf.sequence - last_raw_sequence_; // wraps at 2^32 like the driver's
                if (step == 0 || step > 0x80000000u)
                    step = 1; // a driver that does not count: keep ours increasing
                sequence_ += step;
            }
            frame.sequence = sequence_;
            last_raw_sequence_ = buf.sequence;
            have_raw_sequence_ = true;
        }
        if (xioctl(VIDIOC_QBUF, &buf) < 0) {
            const ReadStatus lost = loseDevice("VIDIOC_QBUF failed: " + errorText(errno));
            return usable ? ReadStatus::Ok : lost; // the copied frame is still good
        }
        if (usable)
            return ReadStatus::Ok;
        if (wait_ms == 0)
            return ReadStatus::Timeout;
    }
}

std::string V4l2Source::describe() const
{
    std::string text = "V4L2 camera '" + path_ + "'";
    if (!card_.empty())
        text += " (" + card_ + ")";
    text += ": " + std::string(toString(format_)) + " " + std::to_string(width_) + "x" + std::to_string(height_);
    if (converted_)
        text += " (converted by libv4l2)";
    text += rate_hz_ > 0.0 ? " at " + rateText(rate_hz_) : " at the device's rate";
    const bool size_differs = (options_.width > 0 && options_.width != width_) ||
                              (options_.height > 0 && options_.height != height_);
    const bool rate_differs = options_.rate_hz > 0.0 && std::abs(options_.rate_hz - rate_hz_) > 0.01;
    if (size_differs || rate_differs) {
        text += " (asked for";
        if (size_differs)
            text += " " + (options_.width > 0 ? std::to_string(options_.width) : "any") + "x" +
                    (options_.height > 0 ? std::to_string(options_.height) : "any");
        if (rate_differs)
            text += " " + rateText(options_.rate_hz);
        text += ")";
    }
    if (lost_)
        text += "; disconnected, reopening (" + lost_reason_ + ")";
    return text;
}

} // namespace lumis

#include "support/fake_v4l2_device.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <poll.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstring>

namespace lumis::test {

using std::chrono::milliseconds;

int FakeCamera::open(const std::string&, int)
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

int FakeCamera::close(int fd)
{
    if (open_fds.erase(fd) == 0)
        return fail(EBADF);
    streaming = false;
    buffers_.clear();
    done_.clear();
    return 0;
}

void* FakeCamera::mmap(std::size_t length, int, std::int64_t offset)
{
    const std::size_t index = static_cast<std::size_t>(offset) / kOffsetStep;
    if (index >= buffers_.size() || length != buffers_[index].memory.size()) {
        errno = EINVAL;
        return MAP_FAILED;
    }
    ++mapped;
    return buffers_[index].memory.data();
}

int FakeCamera::poll(int fd, int timeout_ms)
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

cv::Mat FakeCamera::picture(int width, int height, std::uint32_t sequence)
{
    cv::Mat bgr(height, width, CV_8UC3, cv::Scalar(30, 60, 90));
    cv::circle(bgr, {static_cast<int>(sequence * 7) % width, height / 2}, height / 4, cv::Scalar(250, 200, 20), -1);
    return bgr;
}

bool FakeCamera::hasQueuedBuffer() const
{
    return std::any_of(buffers_.begin(), buffers_.end(), [](const Buffer& b) { return b.queued; });
}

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

} // namespace lumis::test

#include <editor/core/source_stream.hpp>

#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/error.hpp>

namespace lumis::editor {
namespace {

// A frame interval computed from timestamps (n+1)/rate − n/rate can exceed the editor's step of
// 1/rate by a rounding error: without slack such a recording would show every other frame.
constexpr double kIntervalSlackS = 1e-4;

} // namespace

const char* toString(SourceKind kind)
{
    switch (kind) {
    case SourceKind::Still: return "still";
    case SourceKind::Recording: return "recording";
    case SourceKind::Camera: return "camera";
    }
    return "?";
}

SourceStream::SourceStream(std::string location, SourceOpener opener)
    : location_(std::move(location)), opener_(std::move(opener))
{
    if (!opener_)
        opener_ = [](const std::string& where) { return openFrameSource(where); };
    source_ = opener_(location_);
    if (!source_)
        throw Error("cannot open the frame source '" + location_ + "'");
    kind_ = source_->isLive() ? SourceKind::Camera
            : dynamic_cast<const StillImageSource*>(source_.get()) != nullptr ? SourceKind::Still
                                                                                : SourceKind::Recording;
    Frame first;
    const ReadStatus status = source_->read(first, kind_ == SourceKind::Camera ? kFirstCameraFrameTimeoutMs : 0);
    if (status == ReadStatus::Ok) {
        show(std::move(first));
    } else if (kind_ != SourceKind::Camera) {
        throw Error(source_->describe() + ": no frame to show (" + toString(status) + ")");
    } else {
        setProblem(source_->describe() + ": no frame yet (" + toString(status) + ")");
    }
    if (kind_ == SourceKind::Still)
        source_.reset(); // its one frame is all it has
}

SourceStream::~SourceStream() = default;

std::string SourceStream::describe() const
{
    return source_ ? source_->describe() : location_ + " (" + toString(kind_) + ")";
}

void SourceStream::setProblem(std::string problem)
{
    if (problem == problem_)
        return;
    problem_ = std::move(problem);
    ++problem_version_;
}

void SourceStream::show(Frame frame)
{
    frame_ = std::move(frame);
    since_shown_s_ = 0.0;
    ++frames_shown_;
}

bool SourceStream::advance(bool playing, bool step, double dt_s)
{
    if (!source_ || stopped_ || (!playing && !step))
        return false;
    try {
        return kind_ == SourceKind::Camera ? advanceCamera() : advanceRecording(step, playing ? dt_s : 0.0);
    } catch (const Error& e) {
        // A frame that cannot be decoded, a sequence whose frames change size: retrying would
        // fail the same way, so the stream stops where it is.
        stopped_ = true;
        setProblem(std::string(e.what()) + " (stopped on its last frame)");
        return false;
    }
}

bool SourceStream::advanceCamera()
{
    Frame next;
    switch (source_->read(next, 0)) { // the newest frame if one came; the editor never waits
    case ReadStatus::Ok:
        show(std::move(next));
        setProblem({});
        return true;
    case ReadStatus::Timeout: return false;
    case ReadStatus::Reconnecting:
        setProblem(source_->describe() + ": the camera is gone, reconnecting (showing its last frame)");
        return false;
    case ReadStatus::EndOfStream:
        stopped_ = true;
        setProblem(source_->describe() + ": the stream ended (showing its last frame)");
        return false;
    }
    return false;
}

bool SourceStream::readPending()
{
    if (source_->read(pending_, 0) != ReadStatus::Ok) {
        // The end: start again from the first frame.
        source_ = opener_(location_);
        if (!source_ || source_->read(pending_, 0) != ReadStatus::Ok) {
            source_.reset();
            setProblem("'" + location_ + "' gave no frame after starting again (stopped on its last frame)");
            return false;
        }
        ++loops_;
        pending_wrapped_ = true;
    } else {
        pending_wrapped_ = false;
    }
    has_pending_ = true;
    return true;
}

bool SourceStream::advanceRecording(bool step, double dt_s)
{
    since_shown_s_ += dt_s;
    if (!has_pending_ && !readPending())
        return false;
    // The media's own interval to the next frame (the last known one across a loop's seam).
    const double interval = pending_wrapped_ ? last_interval_s_ : pending_.timestamp_s - frame_.timestamp_s;
    if (!step && since_shown_s_ + kIntervalSlackS < interval)
        return false;
    if (!pending_wrapped_ && interval > 0.0)
        last_interval_s_ = interval;
    has_pending_ = false;
    show(std::move(pending_));
    pending_ = {};
    return true;
}

} // namespace lumis::editor

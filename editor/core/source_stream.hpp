#pragma once
// One of a scene's inputs as the editor plays it — the AR camera frame or the 360° source: a
// still image, a video file, an image sequence or a V4L2 camera, opened by the SDK's
// openFrameSource. A still is read once. A recording or a camera moves on only while the editor
// plays (or by one frame per Step), at most one frame per editor frame and a recording never
// faster than its own timestamps, so a slow editor frame slows the recording down rather than
// skipping frames. A recording that ends starts again (it is reopened); a camera that
// disappeared keeps its last frame while the source reconnects, and problem() says so.
#include <lumis/core/capture/frame_source.hpp>

#include <functional>
#include <memory>
#include <string>

namespace lumis::editor {

enum class SourceKind {
    Still,     // one image: read once, never moves
    Recording, // a video file or an image sequence: loops
    Camera,    // a live device: the newest frame, when one came
};

const char* toString(SourceKind kind);

using SourceOpener = std::function<std::unique_ptr<FrameSource>(const std::string& location)>;

// How long the first frame of a camera is waited for when the stream opens.
inline constexpr int kFirstCameraFrameTimeoutMs = 2000;

class SourceStream {
public:
    // Opens `location` (openFrameSource unless `opener` is given) and reads its first frame.
    // Throws lumis::Error naming the location when it cannot be opened or a recording has no
    // frame; a camera that delivers nothing yet opens without a frame (hasFrame() false).
    explicit SourceStream(std::string location, SourceOpener opener = {});
    ~SourceStream();
    SourceStream(const SourceStream&) = delete;
    SourceStream& operator=(const SourceStream&) = delete;

    SourceKind kind() const { return kind_; }
    bool plays() const { return kind_ != SourceKind::Still; }

    // One editor frame: `playing` for `dt_s` seconds, or `step` (the next frame at once).
    // Returns true when frame() is a new frame. Never throws: a recording that cannot be read
    // any further stops on its last frame, with problem() saying why.
    bool advance(bool playing, bool step, double dt_s);

    bool hasFrame() const { return !frame_.data.empty(); }
    const Frame& frame() const { return frame_; } // as the source gave it (YUYV/MJPEG undecoded)
    long long framesShown() const { return frames_shown_; }
    int loops() const { return loops_; } // times a recording started again
    // "" while all is well, else why the picture is not moving ("… is reconnecting").
    const std::string& problem() const { return problem_; }
    // Counts the changes of problem() (a caller logs each new one once).
    unsigned problemVersion() const { return problem_version_; }
    const std::string& location() const { return location_; }
    std::string describe() const;

private:
    bool advanceCamera();
    bool advanceRecording(bool step, double dt_s);
    bool readPending(); // the recording's next frame into pending_, reopening it at its end
    void setProblem(std::string problem);
    void show(Frame frame);

    std::string location_;
    SourceOpener opener_;
    std::unique_ptr<FrameSource> source_;
    SourceKind kind_ = SourceKind::Still;
    Frame frame_, pending_;
    bool has_pending_ = false, pending_wrapped_ = false, stopped_ = false;
    double since_shown_s_ = 0.0;       // play time since frame_ was shown
    double last_interval_s_ = 1.0 / 30; // between the last two frames (across a loop)
    long long frames_shown_ = 0;
    int loops_ = 0;
    std::string problem_;
    unsigned problem_version_ = 0;
};

} // namespace lumis::editor

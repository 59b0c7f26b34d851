#pragma once
// Reading option values: each reader stores the value it read and returns "", or says what the
// value needs ("needs a positive distance in metres"); the message then reads
// "--threshold needs a positive distance in metres, got '-1'" (command_options.hpp).
#include <functional>
#include <string>

namespace lumis::cli {

using ReadValue = std::function<std::string(const std::string& text)>;

// The frame sizes of `live --size`, `live --render-size` and `render --size`: one limit, the
// scene layer's camera limit (kMaxArCameraSide, kMaxArCameraPixels in ar_scene.hpp), which
// bounds what the renderer allocates (~230 bytes a pixel).
inline constexpr int kMinFrameSide = 16;
inline constexpr int kMaxFrameSide = 8192;
inline constexpr long long kMaxFramePixels = 32ll << 20;

// The whole text is a number (std::stod; "1e3" is one).
bool parseNumber(const std::string& text, double& value);
// The whole text is a whole number from 0 to 10⁹ ("16" and "16.0" are; "1.5" and "-1" are not).
bool parseWholeNumber(const std::string& text, int& value);
// "WxH" within the frame-size limit above.
bool parseFrameSize(const std::string& text, int& width, int& height);
// The limit in words, for --help: "each side 16 to 8192, at most 32 Mpx".
std::string frameSizeLimit();

// Any finite number.
ReadValue readNumber(double& value);
// A finite number > 0; `what` names it: "a distance in metres" → "needs a positive distance in metres".
ReadValue readPositive(double& value, const std::string& what);
// A whole number in [min, max]; `needs` is the whole rule: "needs a count ≥ 1".
ReadValue readWhole(int& value, int min, int max, const std::string& needs);
// WxH within the frame-size limit.
ReadValue readFrameSize(int& width, int& height);

} // namespace lumis::cli

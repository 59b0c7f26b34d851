#pragma once
// Differential rendering (Debevec 1998), the AR composite: the renderer draws the modelled real
// scene (e.g. the shadow-catcher floor) twice, with and without the virtual objects, and
//   virtual pixels = L(real + virtual)
//   real pixels    = camera + L(real + virtual) − L(real)
// so a real pixel changes only by what the virtual objects change there (their shadows and
// reflected light), and with no virtual object the composite is the camera frame exactly.
#include <opencv2/core/mat.hpp>

namespace lumis {

// All images are linear RGB of one size. `camera` and the two renders are CV_32FC3 (or CV_32FC4,
// alpha ignored); `virtual_mask` is CV_8UC1 (non-zero where a virtual object covers the pixel)
// or CV_32FC1 coverage in [0, 1] (anti-aliased edges blend). The result is CV_32FC3, clamped at 0.
// Throws lumis::Error for mismatched sizes or types.
cv::Mat differentialComposite(const cv::Mat& camera, const cv::Mat& with_virtual, const cv::Mat& real_only,
                              const cv::Mat& virtual_mask);

} // namespace lumis

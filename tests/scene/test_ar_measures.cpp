// The AR composite's measures (tests/support/ar_measures.hpp) on synthetic images whose answer is
// known in closed form.
#include "support/ar_measures.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace {

using lumis::test::angleBetweenDeg;
using lumis::test::luminanceError;
using lumis::test::maskIou;
using lumis::test::penumbraWidth;
using lumis::test::sampleLine;
using lumis::test::shadowOffset;
using lumis::test::shadowRatio;
using lumis::test::shadowRegion;
using lumis::test::umbraRatio;

cv::Mat maskWith(cv::Size size, const cv::Rect& inside)
{
    cv::Mat m(size, CV_8U, cv::Scalar(0));
    m(inside).setTo(255);
    return m;
}

TEST(ArMeasures, IouOfTwoOverlappingSquares)
{
    // 10×10 squares shifted by 5 columns: 50 pixels shared, 150 covered.
    const cv::Mat a = maskWith({40, 20}, {5, 5, 10, 10}), b = maskWith({40, 20}, {10, 5, 10, 10});
    EXPECT_NEAR(maskIou(a, b), 50.0 / 150.0, 1e-12);
    EXPECT_DOUBLE_EQ(maskIou(a, a), 1.0);
    EXPECT_DOUBLE_EQ(maskIou(a, maskWith({40, 20}, {25, 5, 10, 10})), 0.0);
    EXPECT_THROW(maskIou(a, cv::Mat(10, 10, CV_8U, cv::Scalar(0))), std::invalid_argument);
}

TEST(ArMeasures, ShadowRatioOfASyntheticShadowAndItsBoxMeanEdge)
{
    // A grey camera frame; the composite darkens columns ≥ 50 to 0.4 of it. Luminance of a grey
    // pixel is the grey value (the Rec.709 weights sum to 1).
    const cv::Mat camera(60, 100, CV_32FC3, cv::Scalar(0.5f, 0.5f, 0.5f));
    cv::Mat composite = camera.clone();
    composite(cv::Rect(50, 0, 50, 60)).setTo(cv::Scalar(0.2f, 0.2f, 0.2f));
    const cv::Mat ratio = shadowRatio(composite, camera);
    EXPECT_NEAR(ratio.at<float>(30, 20), 1.0f, 1e-5);
    EXPECT_NEAR(ratio.at<float>(30, 80), 0.4f, 1e-5);
    // Column 51's 5×5 box holds columns 49..53: one lit, four shadowed → (0.5 + 4·0.2)/5 ÷ 0.5.
    EXPECT_NEAR(ratio.at<float>(30, 51), (0.5f + 4 * 0.2f) / 5 / 0.5f, 1e-5);
    // Column 49's holds 47..51: three lit, two shadowed → 0.76, still lit by the 0.8 rule.
    EXPECT_NEAR(ratio.at<float>(30, 49), 0.76f, 1e-5);
    const cv::Mat region = shadowRegion(ratio);
    EXPECT_EQ(cv::countNonZero(region), 51 * 60); // columns 49..99: 48 is (4·0.5 + 0.2)/2.5 = 0.88
    // An object's mask is left out of the region.
    EXPECT_EQ(cv::countNonZero(shadowRegion(ratio, 0.8f, maskWith(ratio.size(), {60, 0, 10, 60}))), 41 * 60);
}

TEST(ArMeasures, UmbraRatioIsOursOverTheReferencesCore)
{
    // The reference's umbra core (ratio < 0.5) is a 20×10 block; ours is 0.3 on its left half and 0.5
    // on the other half, and anything outside the core does not count.
    cv::Mat reference(40, 40, CV_32F, cv::Scalar(1.0f)), ours(40, 40, CV_32F, cv::Scalar(0.1f));
    reference(cv::Rect(10, 10, 20, 10)).setTo(0.35f);
    reference(cv::Rect(10, 20, 20, 5)).setTo(0.6f); // penumbra: not core
    ours(cv::Rect(10, 10, 10, 10)).setTo(0.3f);
    ours(cv::Rect(20, 10, 10, 10)).setTo(0.5f);
    EXPECT_NEAR(umbraRatio(ours, reference), 0.4, 1e-6);
    EXPECT_NEAR(umbraRatio(reference, reference), 0.35, 1e-6);
    // An object over the left half of the core leaves ours at 0.5 over the rest.
    EXPECT_NEAR(umbraRatio(ours, reference, maskWith(ours.size(), {0, 0, 20, 40})), 0.5, 1e-6);
    EXPECT_THROW(umbraRatio(ours, cv::Mat(40, 40, CV_32F, cv::Scalar(1.0f))), std::invalid_argument);
}

TEST(ArMeasures, LuminanceErrorSignedAndAbsolute)
{
    const cv::Mat reference(20, 20, CV_32FC3, cv::Scalar(0.2f, 0.2f, 0.2f));
    const cv::Mat mask = maskWith(reference.size(), {0, 0, 20, 10});
    // Ours 10 % brighter everywhere: a bias, signed and absolute alike.
    const auto bright = luminanceError(reference * 1.1, reference, mask);
    EXPECT_NEAR(bright.signed_relative, 0.1, 1e-6);
    EXPECT_NEAR(bright.absolute_relative, 0.1, 1e-6);
    // Half the mask 20 % brighter, half 20 % darker: no bias, 20 % error; outside the mask ignored.
    cv::Mat mixed = reference * 3.0;
    mixed(cv::Rect(0, 0, 20, 5)).setTo(cv::Scalar(0.24f, 0.24f, 0.24f));
    mixed(cv::Rect(0, 5, 20, 5)).setTo(cv::Scalar(0.16f, 0.16f, 0.16f));
    const auto noisy = luminanceError(mixed, reference, mask);
    EXPECT_NEAR(noisy.signed_relative, 0.0, 1e-6);
    EXPECT_NEAR(noisy.absolute_relative, 0.2, 1e-6);
    // Only green: Y = 0.7152 · G.
    const cv::Mat green(20, 20, CV_32FC3, cv::Scalar(0.0f, 0.28f, 0.0f));
    EXPECT_NEAR(luminanceError(green, reference, mask).signed_relative, 0.7152 * 0.28 / 0.2 - 1.0, 1e-6);
    EXPECT_THROW(luminanceError(reference, reference, cv::Mat(20, 20, CV_8U, cv::Scalar(0))), std::invalid_argument);
}

TEST(ArMeasures, PenumbraWidthOfALinearRampAlongAFloorLine)
{
    // A ratio image with a linear ramp from 0.3 (umbra) to 1 (lit) between columns 40 and 60: the
    // 10–90 % width of a linear ramp of width W is 0.8·W. At 5 mm a pixel: 0.8 · 20 · 5 mm = 8 cm.
    cv::Mat ratio(100, 100, CV_32F);
    for (int x = 0; x < ratio.cols; ++x)
        ratio.col(x).setTo(x <= 40 ? 0.3f : x >= 60 ? 1.0f : 0.3f + 0.7f * static_cast<float>(x - 40) / 20.0f);
    const double metres_per_pixel = 0.005;
    // 81 samples from column 10 to 90: one a pixel.
    const auto across = sampleLine(ratio, {10.0, 15.0}, {90.0, 15.0}, 81);
    EXPECT_NEAR(penumbraWidth(across, metres_per_pixel), 0.08, 1e-6);
    // From light to dark, and at 4 samples a pixel, the same width.
    const auto back = sampleLine(ratio, {90.0, 15.0}, {10.0, 15.0}, 321);
    EXPECT_NEAR(penumbraWidth(back, metres_per_pixel / 4), 0.08, 1e-6);
    // A line across the ramp at 60° to it sees the ramp 1/cos(60°) = 2× wider per unit of length
    // along the line (the width along that line, which is what the line measures).
    const cv::Point2d from{20.0, 5.0}, step{0.5, 0.8660254037844386}; // unit vector at 60° from x
    const auto slanted = sampleLine(ratio, from, from + step * 90.0, 901);
    EXPECT_NEAR(penumbraWidth(slanted, metres_per_pixel / 10), 0.08 / 0.5, 1e-4);
    EXPECT_THROW(penumbraWidth(std::vector<double>(10, 0.5), 1.0), std::invalid_argument);
}

TEST(ArMeasures, ShadowDirectionFromTheObjectToItsShadow)
{
    // An object square centred at (15, 15); a shadow square centred at (35, 35): 45° below the x axis
    // in the image (y down); a reference shadow centred at (35, 15): along x. 45° between them.
    const cv::Size size(60, 60);
    const cv::Mat object = maskWith(size, {10, 10, 11, 11}), shadow = maskWith(size, {30, 30, 11, 11}),
                  reference = maskWith(size, {30, 10, 11, 11});
    const cv::Point2d ours = shadowOffset(object, shadow), theirs = shadowOffset(object, reference);
    EXPECT_NEAR(ours.x, 20.0, 1e-9);
    EXPECT_NEAR(ours.y, 20.0, 1e-9);
    EXPECT_NEAR(angleBetweenDeg(ours, theirs), 45.0, 1e-9);
    EXPECT_NEAR(angleBetweenDeg(theirs, ours), 45.0, 1e-9); // unsigned
    EXPECT_NEAR(angleBetweenDeg(ours, -ours), 180.0, 1e-9);
    EXPECT_THROW(shadowOffset(object, cv::Mat(size, CV_8U, cv::Scalar(0))), std::invalid_argument);
}

} // namespace

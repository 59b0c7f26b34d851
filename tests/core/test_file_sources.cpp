// Recorded sources: a video file (MJPEG AVI written here), image sequences (pattern and
// directory, HDR kept HDR), a repeated still image, the openFrameSource dispatch, and the errors
// for missing files, bad patterns and size changes mid-sequence.
#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <string>

namespace {

using lumis::test::TempDir;

// A frame whose colour encodes its index, so order and identity can be checked after MJPEG.
cv::Mat indexedFrame(int index, int width = 64, int height = 32)
{
    cv::Mat bgr(height, width, CV_8UC3, cv::Scalar(30 + 20 * index, 200 - 15 * index, 90));
    return bgr;
}

std::string writeVideo(const TempDir& dir, int frames, double fps)
{
    const std::string path = dir.file("clip.avi");
    cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(64, 32));
    EXPECT_TRUE(writer.isOpened());
    for (int i = 0; i < frames; ++i)
        writer.write(indexedFrame(i));
    writer.release();
    return path;
}

TEST(FileSources, VideoFileYieldsEveryFrameInOrderAsRgbWithMediaTimestamps)
{
    TempDir dir;
    const std::string path = writeVideo(dir, 6, 15.0);
    auto source = lumis::openFrameSource(path);
    EXPECT_FALSE(source->isLive());
    EXPECT_NE(source->describe().find("64x32"), std::string::npos) << source->describe();
    lumis::Frame frame;
    for (int i = 0; i < 6; ++i) {
        ASSERT_EQ(source->read(frame), lumis::ReadStatus::Ok) << i;
        EXPECT_EQ(frame.format, lumis::PixelFormat::Rgb8);
        EXPECT_EQ(frame.sequence, i);
        EXPECT_NEAR(frame.timestamp_s, i / 15.0, 1e-9);
        const cv::Vec3b rgb = frame.data.at<cv::Vec3b>(16, 32);
        // Written as BGR (30 + 20 i, 200 − 15 i, 90): read back as RGB, within JPEG error.
        EXPECT_NEAR(rgb[0], 90, 4);
        EXPECT_NEAR(rgb[1], 200 - 15 * i, 4);
        EXPECT_NEAR(rgb[2], 30 + 20 * i, 4);
    }
    EXPECT_EQ(source->read(frame), lumis::ReadStatus::EndOfStream);
    EXPECT_EQ(source->read(frame), lumis::ReadStatus::EndOfStream);
}

TEST(FileSources, ImageSequenceFromPatternKeepsHdrValuesAndStopsAtTheFirstGap)
{
    TempDir dir;
    for (int i = 1; i <= 3; ++i) {
        cv::Mat rgb(8, 16, CV_32FC3, cv::Scalar(0.5f, 2.0f * static_cast<float>(i), 40.0f));
        lumis::writeLinearImage(dir.file("f_" + std::to_string(i) + ".exr"), rgb);
    }
    lumis::writeLinearImage(dir.file("f_5.exr"), cv::Mat(8, 16, CV_32FC3, cv::Scalar::all(1.0))); // after a gap
    lumis::ImageSequenceSource source(dir.file("f_%d.exr"), 10.0);
    EXPECT_EQ(source.size(), 3u);
    lumis::Frame frame;
    for (int i = 1; i <= 3; ++i) {
        ASSERT_EQ(source.read(frame), lumis::ReadStatus::Ok);
        EXPECT_EQ(frame.format, lumis::PixelFormat::RgbFloat);
        const cv::Vec3f v = frame.data.at<cv::Vec3f>(4, 8);
        EXPECT_FLOAT_EQ(v[1], 2.0f * static_cast<float>(i));
        EXPECT_FLOAT_EQ(v[2], 40.0f); // above 1: HDR stays HDR
        EXPECT_NEAR(frame.timestamp_s, (i - 1) / 10.0, 1e-12);
    }
    EXPECT_EQ(source.read(frame), lumis::ReadStatus::EndOfStream);
}

TEST(FileSources, ImageSequenceFromDirectoryIsInNameOrderAndRejectsASizeChange)
{
    TempDir dir;
    cv::imwrite(dir.file("b.png"), cv::Mat(4, 8, CV_8UC3, cv::Scalar(0, 0, 200)));
    cv::imwrite(dir.file("a.png"), cv::Mat(4, 8, CV_8UC3, cv::Scalar(0, 0, 100)));
    cv::imwrite(dir.file("c.png"), cv::Mat(6, 8, CV_8UC3, cv::Scalar(0, 0, 50)));
    auto source = lumis::openFrameSource(dir.path().string());
    lumis::Frame frame;
    ASSERT_EQ(source->read(frame), lumis::ReadStatus::Ok);
    EXPECT_EQ(frame.format, lumis::PixelFormat::Rgb8);
    EXPECT_EQ(frame.data.at<cv::Vec3b>(0, 0)[0], 100); // a.png, red channel first
    ASSERT_EQ(source->read(frame), lumis::ReadStatus::Ok);
    EXPECT_EQ(frame.data.at<cv::Vec3b>(0, 0)[0], 200);
    try {
        source->read(frame);
        FAIL() << "a frame of another size must be an error";
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find("c.png"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("8x6"), std::string::npos) << e.what();
    }
}

TEST(FileSources, StillImageRepeatsTheSamePixelsAndCanBeBounded)
{
    TempDir dir;
    cv::imwrite(dir.file("still.png"), cv::Mat(4, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
    lumis::SourceOptions options;
    options.still_rate_hz = 4.0;
    options.still_repeat = 3;
    auto source = lumis::openFrameSource(dir.file("still.png"), options);
    lumis::Frame frame;
    for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(source->read(frame), lumis::ReadStatus::Ok);
        EXPECT_EQ(frame.data.at<cv::Vec3b>(2, 2), cv::Vec3b(3, 2, 1));
        EXPECT_DOUBLE_EQ(frame.timestamp_s, i / 4.0);
    }
    EXPECT_EQ(source->read(frame), lumis::ReadStatus::EndOfStream);
}

void expectErrorMentioning(const std::string& location, const std::string& text)
{
    try {
        lumis::openFrameSource(location);
        FAIL() << location << " should not open";
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
}

TEST(FileSources, BadLocationsGetErrorsThatNameThem)
{
    TempDir dir;
    expectErrorMentioning(dir.file("missing.avi"), "missing.avi");
    expectErrorMentioning(dir.file("missing.png"), "missing.png");
    expectErrorMentioning(dir.file("nothing_%04d.exr"), "no image files");
    expectErrorMentioning(dir.file("bad_%s_%d.exr"), "one %d");
    expectErrorMentioning("", "no frame source");
    // A file that exists but is no video.
    {
        std::FILE* f = std::fopen(dir.file("text.avi").c_str(), "w");
        ASSERT_NE(f, nullptr);
        std::fputs("not a video at all", f);
        std::fclose(f);
    }
    expectErrorMentioning(dir.file("text.avi"), "text.avi");
    EXPECT_THROW(lumis::ImageSequenceSource(dir.path().string(), 0.0), lumis::Error);
}

TEST(FileSources, FormatAndStatusNamesAreReadable)
{
    EXPECT_STREQ(lumis::toString(lumis::PixelFormat::Mjpeg), "MJPEG");
    EXPECT_STREQ(lumis::toString(lumis::PixelFormat::Yuyv), "YUYV");
    EXPECT_STREQ(lumis::toString(lumis::ReadStatus::Reconnecting), "reconnecting");
}

} // namespace

#pragma once
// Shared by the image I/O tests (header-only): the ImageIo fixture (a fresh temp dir per test),
// a pixel read-out, a random linear RGB pattern and a raw byte writer.
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace lumis::test {

inline cv::Vec3f rgbAt(const cv::Mat& m, int x, int y) { return m.at<cv::Vec3f>(y, x); }

// A W x H linear RGB test pattern: different values per pixel and channel, within [lo, hi].
inline cv::Mat makePattern(int w, int h, float lo, float hi, std::uint32_t seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> dist(lo, hi);
    cv::Mat m(h, w, CV_32FC3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<cv::Vec3f>(y, x) = cv::Vec3f(dist(rng), dist(rng), dist(rng));
    return m;
}

inline void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes)
{
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

class ImageIo : public ::testing::Test {
protected:
    TempDir dir;
};

} // namespace lumis::test

// Depth maps from files (histvs/io/depth_map_file.hpp): 16-bit images in
// sensor units, raw float32 maps, and every way the input can be wrong.
#include "histvs/io/depth_map_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "histvs/error.hpp"

using namespace histvs;

namespace {

std::filesystem::path tempDir() {
  const auto d = std::filesystem::temp_directory_path() /
                 ("histvs_depth_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(d);
  return d;
}

void writeRaw(const std::filesystem::path& p, const std::vector<float>& v) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(float)));
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "no exception";
}

}  // namespace

TEST(DepthMapIo, SixteenBitImagesAreMillimetresByDefaultAndZeroStaysAHole) {
  const auto dir = tempDir();
  cv::Mat mm(6, 8, CV_16UC1, cv::Scalar(750));
  mm.at<std::uint16_t>(2, 3) = 0;
  ASSERT_TRUE(cv::imwrite((dir / "d.png").string(), mm));
  const cv::Mat z = io::readDepthMap((dir / "d.png").string(), {}, 8, 6);
  ASSERT_EQ(z.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(z.at<float>(0, 0), 0.75f);
  EXPECT_EQ(z.at<float>(2, 3), 0.0f);
  const cv::Mat tenths = io::readDepthMap((dir / "d.png").string(), {0.0001, 0, 0}, 8, 6);
  EXPECT_FLOAT_EQ(tenths.at<float>(1, 1), 0.075f);
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "d.png").string(), {}, 9, 6); }).find("8 x 6"), std::string::npos);
  // An 8-bit image is not a depth map.
  ASSERT_TRUE(cv::imwrite((dir / "grey.png").string(), cv::Mat(6, 8, CV_8UC1, cv::Scalar(3))));
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "grey.png").string(), {}, 8, 6); }).find("16-bit"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(DepthMapIo, RawFloatMapsHaveASizeAndKeepInfinityForNothingThere) {
  const auto dir = tempDir();
  std::vector<float> v(4 * 3, 1.25f);
  v[5] = std::numeric_limits<float>::infinity();
  writeRaw(dir / "d.f32", v);
  const cv::Mat z = io::readDepthMap((dir / "d.f32").string(), {}, 4, 3);
  EXPECT_FLOAT_EQ(z.at<float>(0, 0), 1.25f);
  EXPECT_TRUE(std::isinf(z.at<float>(1, 1)));
  const cv::Mat cm = io::readDepthMap((dir / "d.f32").string(), {0.01, 4, 3}, 4, 3);
  EXPECT_FLOAT_EQ(cm.at<float>(0, 0), 0.0125f);
  // A size that does not match the file, or the images.
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "d.f32").string(), {}, 5, 3); }).find("bytes"), std::string::npos);
  EXPECT_NE(messageOf([&] {
              io::readDepthMap((dir / "d.f32").string(), {1, 3, 4}, 4, 3);
            }).find("3 x 4"),
            std::string::npos);
  // NaN and negative depths name their pixel.
  v[6] = std::nanf("");
  writeRaw(dir / "nan.raw", v);
  const std::string nan = messageOf([&] { io::readDepthMap((dir / "nan.raw").string(), {}, 4, 3); });
  EXPECT_NE(nan.find("(2, 1)"), std::string::npos) << nan;
  EXPECT_NE(nan.find("nan"), std::string::npos) << nan;
  v[6] = -1;
  writeRaw(dir / "neg.bin", v);
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "neg.bin").string(), {}, 4, 3); }).find("-1"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(DepthMapIo, UnreadableFilesAreRefusedWithTheirName) {
  const auto dir = tempDir();
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "missing.png").string(), {}, 4, 3); }).find("missing.png"),
            std::string::npos);
  std::ofstream((dir / "junk.png").string()) << "not an image at all";
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "junk.png").string(), {}, 4, 3); }).find("not a PNG"),
            std::string::npos);
  std::ofstream((dir / "d.txt").string()) << "1 2 3";
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "d.txt").string(), {}, 4, 3); }).find("extension"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              io::readDepthMap((dir / "junk.png").string(), {-1, 0, 0}, 4, 3);
            }).find("scale"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(DepthMapIo, AMapWithNoUsableDepthOrAScaleBeyondReasonIsRefused) {
  const auto dir = tempDir();
  // All zeros (never measured), all +inf (nothing there): no depth to build
  // an interaction matrix on.
  ASSERT_TRUE(cv::imwrite((dir / "zeros.png").string(), cv::Mat(6, 8, CV_16UC1, cv::Scalar(0))));
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "zeros.png").string(), {}, 8, 6); }).find("no usable depth"),
            std::string::npos);
  writeRaw(dir / "inf.f32", std::vector<float>(12, std::numeric_limits<float>::infinity()));
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "inf.f32").string(), {}, 4, 3); }).find("all its 12 pixels"),
            std::string::npos);
  // One measured pixel is enough to be a map.
  std::vector<float> one(12, 0.0f);
  one[7] = 0.5f;
  writeRaw(dir / "one.f32", one);
  EXPECT_FLOAT_EQ(io::readDepthMap((dir / "one.f32").string(), {}, 4, 3).at<float>(1, 3), 0.5f);
  // A scale that makes every unit infinite, or a raw depth beyond float.
  ASSERT_TRUE(cv::imwrite((dir / "mm.png").string(), cv::Mat(6, 8, CV_16UC1, cv::Scalar(800))));
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "mm.png").string(), {1e300, 0, 0}, 8, 6); }).find("at most 1000"),
            std::string::npos);
  writeRaw(dir / "big.f32", std::vector<float>(12, 1e38f));
  EXPECT_NE(messageOf([&] { io::readDepthMap((dir / "big.f32").string(), {1000, 0, 0}, 4, 3); })
                .find("beyond float's range"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

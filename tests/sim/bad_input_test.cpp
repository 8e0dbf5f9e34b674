// Bad input gets an exception with a sentence naming the bad value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "histvs/error.hpp"
#include "histvs/histogram_grid.hpp"
#include "histvs/matusita.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/photometric.hpp"
#include "histvs_sim/render/texture.hpp"

using namespace histvs;

namespace {

const CameraParameters kCam{386, 386, 160, 120};

template <class F>
void expectMessage(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(BadInput, HistogramGridRejectsBadOptionsAndImages) {
  HistogramGridOptions o;
  o.bins = 1;
  expectMessage([&] { HistogramGrid(o, kCam, 320, 240); }, "got 1");
  o.bins = 257;
  expectMessage([&] { HistogramGrid(o, kCam, 320, 240); }, "257");
  o = {};
  o.grid_x = 16;
  o.grid_y = 16;
  expectMessage([&] { HistogramGrid(o, kCam, 80, 60); }, "min_window_pixels");
  o = {};
  o.spline_order = 3;
  expectMessage([&] { HistogramGrid(o, kCam, 320, 240); }, "order 3");
  expectMessage([&] { HistogramGrid({}, {0, 386, 160, 120}, 320, 240); }, "px");
  expectMessage([&] { HistogramGrid({}, {386, std::nan(""), 160, 120}, 320, 240); }, "py");

  HistogramGrid g({}, kCam, 320, 240);
  cv::Mat im(240, 320, CV_8UC1, cv::Scalar(100)), small(200, 320, CV_8UC1, cv::Scalar(100));
  expectMessage([&] { g.compute(GreyView(), 1.0); }, "empty");
  expectMessage([&] { g.compute(greyView(small), 1.0); }, "320 x 200");
  expectMessage([&] { g.compute(greyView(im), 0.0); }, "got 0");
  expectMessage([&] { g.compute(greyView(im), -2.0); }, "-2");
  expectMessage([&] { g.compute(greyView(im), std::numeric_limits<double>::infinity()); }, "inf");
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(1.0f));
  depth.at<float>(100, 50) = -1.0f;
  expectMessage([&] { g.compute(greyView(im), depthView(depth)); }, "(50, 100)");
  depth.at<float>(100, 50) = std::numeric_limits<float>::quiet_NaN();
  expectMessage([&] { g.compute(greyView(im), depthView(depth)); }, "nan");
  HistogramGridOptions bins32;
  bins32.bins = 32;
  HistogramGrid other(bins32, kCam, 320, 240);
  Eigen::VectorXd rho;
  expectMessage([&] { matusita(g, other, rho); }, "not been computed");
}

TEST(BadInput, PhotometricRejectsMismatchedImages) {
  Photometric ph({}, kCam, 320, 240);
  cv::Mat im(240, 320, CV_8UC1, cv::Scalar(100)), wrong(240, 321, CV_8UC1, cv::Scalar(100));
  expectMessage([&] { ph.normalEquations(greyView(im), 1.0); }, "setDesired");
  expectMessage([&] { ph.setDesired(greyView(wrong)); }, "321 x 240");
  ph.setDesired(greyView(im));
  expectMessage([&] { ph.normalEquations(greyView(wrong), 1.0); }, "321 x 240");
  expectMessage([&] { ph.normalEquations(greyView(im), std::nan("")); }, "nan");
  PhotometricOptions po;
  po.border = 1;
  expectMessage([&] { Photometric(po, kCam, 320, 240); }, "got 1");
}

TEST(BadInput, UnreadableTextureNamesTheFile) {
  expectMessage([] { sim::loadTexture("/nonexistent/klimt.png"); }, "/nonexistent/klimt.png");
  expectMessage([] { sim::loadTexture("/etc/hostname"); }, "/etc/hostname");
}

TEST(BadInput, TexturesOfAnyFormatComeBackAsEightBitGrey) {
  // Found by fuzz_image_loader: OpenCV returns .hdr files as three float
  // channels whatever the read flag; NaN and out-of-range values included.
  const std::string path = (std::filesystem::temp_directory_path() / "histvs-texture-test.hdr").string();
  cv::Mat hdr(8, 6, CV_32FC3, cv::Scalar(0.5f, 0.25f, 2.0f));
  hdr.at<cv::Vec3f>(0, 0) = {std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f};
  ASSERT_TRUE(cv::imwrite(path, hdr));
  const cv::Mat t = sim::loadTexture(path);
  EXPECT_EQ(t.type(), CV_8UC1);
  EXPECT_EQ(t.size(), cv::Size(6, 8));
  std::filesystem::remove(path);
}

TEST(BadInput, TexturesInFormatsHistvsDoesNotListAreRefusedBeforeDecoding) {
  // Found by fuzz_image_loader: a file with the DICOM signature made OpenCV's
  // GDCM decoder abort the process.
  const std::string path = (std::filesystem::temp_directory_path() / "histvs-texture-test.dcm").string();
  {
    std::ofstream out(path, std::ios::binary);
    const std::string preamble(128, '\0');
    out << preamble << "DICM";
  }
  try {
    sim::loadTexture(path);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("not an image format"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

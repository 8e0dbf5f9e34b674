// Recorded sequences on disk (histvs_sim/files/recorded_sequence.hpp): file
// patterns, folders and videos, ViSP's depth files and pose files, the depth
// camera's registration (`histvs replay` on them:
// tests/cli/replay_cli_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "histvs/error.hpp"
#include "histvs_sim/files/pose_file.hpp"
#include "histvs_sim/files/recorded_sequence.hpp"
#include "histvs_sim/files/visp_depth_file.hpp"
#include "shell_support.hpp"
#include "visp_images.hpp"

using namespace histvs;
namespace fs = std::filesystem;
using histvs::test::kCastle;

namespace {

// The Castle-simu sequence's camera (Config/chateau.xml), and its depth
// camera 5 cm to the side: ViSP's tests give the depth camera depth_M_color
// = a translation of -5 cm along x, so the depth camera sits at x = +5 cm in
// the image camera's frame.
const CameraParameters kCastleCamera{700, 700, 320, 240};
const Pose kCastleDepthInImage = poseFromVector((Vector6d() << 0.05, 0, 0, 0, 0, 0).finished());

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

template <class F>
void expectMessage(F f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming '" << part << "'";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

sim::SequenceOptions castle() {
  sim::SequenceOptions o;
  o.images = kCastle + "/Images/Image_%04d.pgm";
  o.depth = kCastle + "/Depth/Depth_%04d.bin";
  o.poses = kCastle + "/CameraPose/Camera_%03d.txt";
  return o;
}

// Intersection over union of the pixels the depth map measures and those
// that show the scene (the renderer's background is grey level 64). The
// sequence's depth maps leave out the textured cube of its images, so even
// the registered map stays below 1.
double maskAgreement(const cv::Mat& image, const cv::Mat& depth) {
  long both = 0, either = 0;
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) {
      const bool seen = image.at<std::uint8_t>(v, u) != 64, measured = depth.at<float>(v, u) > 0;
      both += seen && measured;
      either += seen || measured;
    }
  return static_cast<double>(both) / static_cast<double>(either);
}

}  // namespace

TEST(PoseFile, ReadsMatricesRowsAndPoseVectorsAndNamesWhatIsWrong) {
  const fs::path d = test::freshDir("pose-file", "formats");
  fs::create_directories(d);
  const Pose want = poseFromVector((Vector6d() << 0.1, -0.2, 0.6, 0.3, -0.1, 0.2).finished());
  std::ostringstream m16, m12, v6;
  m16.precision(17);
  m12.precision(17);
  v6.precision(17);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      m16 << want.matrix()(r, c) << (c < 3 ? " " : "\n");
      if (r < 3) m12 << want.matrix()(r, c) << " ";
    }
  }
  const Vector6d r = vectorFromPose(want);
  for (int i = 0; i < 6; ++i) v6 << r(i) << "\n";
  write(d / "m16.txt", m16.str());
  write(d / "m12.txt", m12.str());
  write(d / "v6.txt", v6.str());
  for (const char* f : {"m16.txt", "m12.txt", "v6.txt"})
    EXPECT_TRUE(sim::loadPoseFile((d / f).string()).isApprox(want, 1e-12)) << f;
  std::string one_line = v6.str();
  for (char& c : one_line)
    if (c == '\n') c = ' ';
  write(d / "list.txt", "# cMo per frame\n" + m12.str() + "\n\n" + one_line + "\n");
  const std::vector<Pose> list = sim::loadPoseList((d / "list.txt").string());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_TRUE(list[1].isApprox(want, 1e-12));

  write(d / "five.txt", "1 2 3 4 5");
  expectMessage([&] { sim::loadPoseFile((d / "five.txt").string()); }, "holds 5 numbers");
  write(d / "word.txt", "1 0 0 0 0 1 0 0 0 0 1 x 0 0 0 1");
  expectMessage([&] { sim::loadPoseFile((d / "word.txt").string()); }, "'x'");
  write(d / "row.txt", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 2");
  expectMessage([&] { sim::loadPoseFile((d / "row.txt").string()); }, "0 0 0 1");
  write(d / "skew.txt", "1 0.1 0 0 0 1 0 0 0 0 1 0 0 0 0 1");
  expectMessage([&] { sim::loadPoseFile((d / "skew.txt").string()); }, "orthonormal");
  write(d / "list.txt", m12.str() + "\n1 2 3\n");
  expectMessage([&] { sim::loadPoseList((d / "list.txt").string()); }, "line 2");
  expectMessage([&] { sim::loadPoseFile((d / "none.txt").string()); }, "none.txt");
}

TEST(VispDepthFile, ReadsItsHeaderAndUnitsAndRefusesAFileThatIsNotOne) {
  const fs::path d = test::freshDir("visp-depth", "files");
  fs::create_directories(d);
  const std::uint32_t h = 2, w = 3;
  const std::uint16_t units[6] = {0, 1, 32768, 100, 200, 65535};
  {
    std::ofstream out(d / "ok.bin", std::ios::binary);
    out.write(reinterpret_cast<const char*>(&h), 4);
    out.write(reinterpret_cast<const char*>(&w), 4);
    out.write(reinterpret_cast<const char*>(units), sizeof units);
  }
  EXPECT_TRUE(sim::isVispDepthFile((d / "ok.bin").string()));
  const cv::Mat m = sim::loadVispDepthFile((d / "ok.bin").string(), 0, 3, 2);
  ASSERT_EQ(m.type(), CV_32FC1);
  EXPECT_EQ(m.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 2), static_cast<float>(32768 * sim::kVispDepthScale));
  EXPECT_FLOAT_EQ(m.at<float>(1, 2), static_cast<float>(65535 * sim::kVispDepthScale));
  expectMessage([&] { sim::loadVispDepthFile((d / "ok.bin").string(), 0, 4, 2); }, "3 x 2 but the images are 4 x 2");
  {
    std::ofstream out(d / "short.bin", std::ios::binary);
    out.write(reinterpret_cast<const char*>(&h), 4);
    out.write(reinterpret_cast<const char*>(&w), 4);
    out.write(reinterpret_cast<const char*>(units), 4);
  }
  EXPECT_FALSE(sim::isVispDepthFile((d / "short.bin").string()));
  expectMessage([&] { sim::loadVispDepthFile((d / "short.bin").string(), 0, 3, 2); }, "not one of ViSP's depth files");
}

TEST(RecordedSequence, PatternsFoldersAndTheirFrameNumbers) {
  const fs::path d = test::freshDir("sequence", "pattern");
  fs::create_directories(d / "frames");
  for (int k = 1; k <= 6; ++k)
    cv::imwrite((d / "frames" / ("f_" + std::string(k < 10 ? "00" : "0") + std::to_string(k) + ".png")).string(),
                cv::Mat(24, 32, CV_8UC1, cv::Scalar(10 * k)));
  write(d / "poses.txt", "0 0 0.5 0 0 0\n0 0 0.6 0 0 0\n0 0 0.7 0 0 0\n0 0 0.8 0 0 0\n0 0 0.9 0 0 0\n0 0 1.0 0 0 0\n");
  const CameraParameters cam{30, 30, 16, 12};
  sim::SequenceOptions o;
  o.images = (d / "frames" / "f_%03d.png").string();
  o.poses = (d / "poses.txt").string();
  o.step = 2;
  sim::RecordedSequence s(o, cam);
  EXPECT_EQ(s.numbers(), (std::vector<int>{1, 3, 5}));  // the pattern starts at 1
  EXPECT_EQ(s.width(), 32);
  EXPECT_EQ(s.height(), 24);
  const sim::LoadedFrame f = s.load(3);
  EXPECT_EQ(f.image.at<std::uint8_t>(0, 0), 30);
  ASSERT_TRUE(f.cMo.has_value());
  EXPECT_DOUBLE_EQ(f.cMo->translation().z(), 0.7);  // line 3 of the list for frame 3
  expectMessage([&] { s.load(7); }, "frames are 1..6");

  o.first = 2;
  o.last = 4;
  o.step = 1;
  EXPECT_EQ(sim::RecordedSequence(o, cam).numbers(), (std::vector<int>{2, 3, 4}));
  o.last = 9;
  expectMessage([&] { sim::RecordedSequence(o, cam); }, "f_007.png");

  sim::SequenceOptions folder;
  folder.images = (d / "frames").string();
  folder.last = 1;
  sim::RecordedSequence sf(folder, cam);
  EXPECT_EQ(sf.numbers(), (std::vector<int>{0, 1}));
  EXPECT_EQ(sf.load(1).image.at<std::uint8_t>(0, 0), 20);
  EXPECT_EQ(sf.source(1), (d / "frames" / "f_002.png").string());
  expectMessage([&] { sf.source(6); }, "frames are 0..5");

  sim::SequenceOptions bad;
  bad.images = (d / "frames" / "f_%03d_%d.png").string();
  expectMessage([&] { bad.validate(); }, "one integer conversion");
  bad.images = (d / "nothing").string();
  expectMessage([&] { sim::RecordedSequence(bad, cam); }, "neither a folder nor a file pattern");
  bad.images.clear();
  expectMessage([&] { bad.validate(); }, "exactly one of images");
  bad.images = o.images;
  bad.depth_format = "tiff32";
  expectMessage([&] { bad.validate(); }, "tiff32");
}

TEST(RecordedSequence, CastleSimuDepthMapsLineUpWithTheImageOnceRegistered) {
  if (!fs::exists(kCastle)) GTEST_SKIP() << kCastle << " is not installed (visp-images-data)";
  sim::SequenceOptions raw = castle();
  sim::RecordedSequence as_recorded(raw, kCastleCamera);
  ASSERT_EQ(as_recorded.numbers().size(), 40u);
  EXPECT_EQ(as_recorded.numbers().front(), 1);
  sim::SequenceOptions registered = castle();
  registered.colour_M_depth = kCastleDepthInImage;
  sim::RecordedSequence seq(registered, kCastleCamera);
  sim::SequenceOptions wrong = castle();
  wrong.colour_M_depth = kCastleDepthInImage.inverse();
  sim::RecordedSequence other_side(wrong, kCastleCamera);
  for (int n : {1, 20, 40}) {
    const sim::LoadedFrame a = as_recorded.load(n), b = seq.load(n), c = other_side.load(n);
    ASSERT_EQ(b.depth.size(), cv::Size(640, 480));
    ASSERT_TRUE(b.cMo.has_value());
    const double before = maskAgreement(a.image, a.depth), after = maskAgreement(b.image, b.depth),
                 opposite = maskAgreement(c.image, c.depth);
    EXPECT_GT(after, 0.65) << "frame " << n;
    EXPECT_LT(before, after - 0.3) << "frame " << n;
    EXPECT_LT(opposite, before) << "frame " << n;
    double lo = 1e9, hi = 0;
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u)
        if (const float z = b.depth.at<float>(v, u); z > 0) {
          lo = std::min(lo, static_cast<double>(z));
          hi = std::max(hi, static_cast<double>(z));
        }
    EXPECT_GT(lo, 0.2) << "frame " << n;
    EXPECT_LT(hi, 1.5) << "frame " << n;
  }
}


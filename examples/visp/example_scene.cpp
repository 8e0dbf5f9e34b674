#include "example_scene.hpp"

#include <visp3/core/vpImageTools.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/io/vpImageIo.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "%s\nusage: <example> [--init tx,ty,tz,rx,ry,rz] [--max-iterations N] [--delay D] [--out DIR]\n",
               why.c_str());
  std::exit(2);
}

std::vector<double> numbers(const std::string& text, std::size_t count, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) usage("Option " + option + ": '" + item + "' is not a number.");
    out.push_back(v);
  }
  if (out.size() != count) usage("Option " + option + " expects " + std::to_string(count) + " numbers, got '" + text + "'.");
  return out;
}

// Written beside, then renamed: an interrupted run leaves no half file.
void writeAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::ofstream(tmp) << text;
  std::filesystem::rename(tmp, path);
}

void writeImageAtomic(const std::string& path, const vpImage<unsigned char>& I) {
  const std::string tmp = path + ".tmp.png";
  vpImageIo::write(I, tmp);
  std::filesystem::rename(tmp, path);
}

}  // namespace

ExampleScene::ExampleScene(int argc, char** argv) {
  std::string init, name = std::filesystem::path(argv[0]).filename().string();
  out_ = "out/visp-" + name;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage("Option " + a + " needs a value.");
    if (a == "--init") init = argv[++i];
    else if (a == "--out") out_ = argv[++i];
    else if (a == "--max-iterations") max_iterations_ = static_cast<int>(numbers(argv[++i], 1, a)[0]);
    else if (a == "--delay") delay_ = static_cast<int>(numbers(argv[++i], 1, a)[0]);
    else usage("Unknown option " + a + ".");
  }
  if (max_iterations_ < 1) usage("Option --max-iterations must be at least 1.");
  if (delay_ < 0 || delay_ > 16) usage("Option --delay must be 0..16 periods.");

  std::string images = vpIoTools::getViSPImagesDataPath();
  if (images.empty()) images = "/usr/share/visp-images-data/ViSP-images";
  vpImage<unsigned char> texture;
  vpImageIo::read(texture, vpIoTools::createFilePath(images, "Klimt/Klimt.pgm"));
  vpColVector X[4];
  const double corners[4][2] = {{-0.3, -0.215}, {0.3, -0.215}, {0.3, 0.215}, {-0.3, 0.215}};
  for (int i = 0; i < 4; ++i) X[i] = corners_[i] = vpColVector({corners[i][0], corners[i][1], 0.0, 1.0});
  for (vpColVector& x : X) x.resize(3, false);
  sim_.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
  sim_.setCleanPreviousImage(true, vpColor::black);
  sim_.init(texture, X);

  cdMo_[2][3] = 1;
  Id_.resize(240, 320, 0);
  sim_.setCameraPosition(cdMo_);
  sim_.getImage(Id_, cam_);
  if (init.empty()) {
    cMo_.buildFrom(0, 0, 1.2, vpMath::rad(15), vpMath::rad(-5), vpMath::rad(20));
  } else {
    const std::vector<double> r = numbers(init, 6, "--init");
    const vpHomogeneousMatrix cdMc(r[0], r[1], r[2], vpMath::rad(r[3]), vpMath::rad(r[4]), vpMath::rad(r[5]));
    cMo_ = cdMc.inverse() * cdMo_;
  }
  robot_.setSamplingTime(0.04);
  robot_.setPosition(cMo_.inverse());  // the world frame is the object's
  I_.resize(240, 320, 0);
  initial_ = acquire();
}

const vpImage<unsigned char>& ExampleScene::acquire() {
  sim_.setCameraPosition(cMo_);
  sim_.getImage(I_, cam_);
  return I_;
}

std::pair<double, double> ExampleScene::poseError() const {
  const vpHomogeneousMatrix e = cdMo_ * cMo_.inverse();
  return {e.getTranslationVector().frobeniusNorm(), vpMath::deg(vpThetaUVector(e.getRotationMatrix()).getTheta())};
}

void ExampleScene::send(const vpColVector& v, double feature_error, int stage, const std::string& status) {
  const auto [t, r] = poseError();
  rows_.push_back({v, feature_error, t, r, stage, status});
  pending_.push_back(v);
  vpColVector applied(6, 0.0);
  if (static_cast<int>(pending_.size()) > delay_) {
    applied = pending_.front();
    pending_.pop_front();
  }
  robot_.setVelocity(vpRobot::CAMERA_FRAME, applied);
  cMo_ = robot_.getPosition().inverse();
  for (const vpColVector& X : corners_)
    if ((cMo_ * X)[2] < 0.05) left_ = true;
}

int ExampleScene::finish(const std::string& method, const std::vector<std::string>& stages,
                         const std::string& termination) {
  std::filesystem::create_directories(out_);
  const auto path = [&](const char* f) { return (std::filesystem::path(out_) / f).string(); };
  std::ostringstream csv;
  csv << "iteration,time_s,vx,vy,vz,wx,wy,wz,feature_error,translation_error_m,rotation_error_deg,stage,status\n";
  csv.precision(9);
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const Row& r = rows_[i];
    csv << i << ',' << 0.04 * static_cast<double>(i);
    for (unsigned j = 0; j < 6; ++j) csv << ',' << r.v[j];
    csv << ',' << r.feature_error << ',' << r.translation_m << ',' << r.rotation_deg << ',' << r.stage << ','
        << r.status << '\n';
  }
  writeAtomic(path("trajectory.csv"), csv.str());
  const auto [t0, r0] = rows_.empty() ? poseError() : std::make_pair(rows_[0].translation_m, rows_[0].rotation_deg);
  const auto [t, r] = poseError();
  const bool success = t < 1e-3 && r < 0.1;
  const std::string ended = left_ ? "left-workspace" : termination;
  std::ostringstream json;
  json.precision(9);
  json << "{\n  \"scenario\": \"ViSP photometric example\",\n  \"method\": {\"name\": \"" << method << "\", \"stages\": [";
  for (std::size_t i = 0; i < stages.size(); ++i) json << (i ? ", " : "") << "{\"kind\": \"" << stages[i] << "\"}";
  json << "]},\n  \"success\": " << (success ? "true" : "false") << ",\n  \"termination\": \"" << ended
       << "\",\n  \"delay_frames\": " << delay_ << ",\n  \"iterations\": " << rows_.size() << ",\n  \"initial_translation_error_m\": " << t0
       << ",\n  \"initial_rotation_error_deg\": " << r0 << ",\n  \"final_translation_error_m\": " << t
       << ",\n  \"final_rotation_error_deg\": " << r << "\n}\n";
  writeAtomic(path("summary.json"), json.str());
  vpImage<unsigned char> diff;
  writeImageAtomic(path("desired.png"), Id_);
  writeImageAtomic(path("initial.png"), initial_);
  writeImageAtomic(path("final.png"), left_ ? I_ : acquire());
  vpImageTools::imageDifference(initial_, Id_, diff);
  writeImageAtomic(path("diff_initial.png"), diff);
  vpImageTools::imageDifference(I_, Id_, diff);
  writeImageAtomic(path("diff_final.png"), diff);
  std::printf("%s: %s after %zu iterations (%s): from %.1f mm %.2f deg to %.4f mm %.5f deg (report in %s)\n",
              method.c_str(), success ? "converged" : "NOT converged", rows_.size(), ended.c_str(), t0 * 1e3,
              r0, t * 1e3, r, out_.c_str());
  return success ? 0 : 1;
}

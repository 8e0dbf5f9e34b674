#include "report.hpp"

#include <cstdio>

namespace histvs::cli {

nlohmann::json summaryJson(const ServoSummary& s) {
  return {{"converged", s.converged},
          {"stop_reason", s.stop_reason},
          {"iterations", s.iterations},
          {"initial_translation_error_m", s.initial_error.translation_m},
          {"initial_rotation_error_deg", s.initial_error.rotation_deg},
          {"final_translation_error_m", s.final_error.translation_m},
          {"final_rotation_error_deg", s.final_error.rotation_deg},
          {"mean_feature_ms", s.mean_feature_ms},
          {"wall_time_s", s.wall_time_s}};
}

std::string trajectoryCsv(const ServoSummary& s) {
  std::string out =
      "iteration,time_s,vx,vy,vz,wx,wy,wz,feature_error,translation_error_m,rotation_error_deg,phase\n";
  char line[512];
  for (const IterationRecord& r : s.records) {
    std::snprintf(line, sizeof line, "%d,%.4f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", r.iteration,
                  r.time_s, r.velocity(0), r.velocity(1), r.velocity(2), r.velocity(3), r.velocity(4), r.velocity(5),
                  r.feature_error, r.translation_error_m, r.rotation_error_deg, r.phase);
    out += line;
  }
  return out;
}

cv::Mat differenceImage(const cv::Mat& current, const cv::Mat& desired) {
  cv::Mat d(current.size(), CV_8UC1);
  for (int v = 0; v < current.rows; ++v)
    for (int u = 0; u < current.cols; ++u)
      d.at<std::uint8_t>(v, u) =
          static_cast<std::uint8_t>(128 + (static_cast<int>(current.at<std::uint8_t>(v, u)) -
                                           static_cast<int>(desired.at<std::uint8_t>(v, u))) / 2);
  return d;
}

}  // namespace histvs::cli

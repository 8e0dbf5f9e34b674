#include "histvs/replay.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "histvs/error.hpp"
#include "rank_median.hpp"

namespace histvs {

namespace {

std::optional<double> angleDeg(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0 && nb > 0)) return std::nullopt;
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0)) * 180.0 / M_PI;
}

// Whether |e|^2 is the cost a stage's normal equations model: not when robust
// weights or a combined stage's weighting enter H and g (docs/replay.md
// [predicted-change]).
bool unweighted(const Stage& s) {
  return std::visit(
      [](const auto& o) {
        using T = std::decay_t<decltype(o)>;
        if constexpr (std::is_same_v<T, CombinedServoOptions>)
          return false;
        else if constexpr (std::is_same_v<T, MutualInformationServoOptions>)
          return true;
        else
          return !o.robust;
      },
      s.options);
}

// The normal equations of one stage at one frame, from the probe feature
// that reads frames as the servo's stage does.
struct Evaluated {
  int stage = -1;
  NormalEquations ne;
  Pose cMo;
  std::size_t record = 0;
};

}  // namespace

void ReplayOptions::validate() const {
  if (!(std::isfinite(min_goal_distance) && min_goal_distance >= 0))
    detail::fail("The replay's min_goal_distance must be finite and non-negative, got ", min_goal_distance, ".");
}

std::optional<double> twistAngleDeg(const Vector6d& a, const Vector6d& b, double z) {
  if (!(std::isfinite(z) && z > 0)) detail::fail("The depth that scales the twists must be positive, got ", z, ".");
  Vector6d sa = a, sb = b;
  sa.head<3>() /= z;
  sb.head<3>() /= z;
  return angleDeg(sa, sb);
}

ReplayResult replay(const Method& method, const CameraParameters& camera, int width, int height,
                    const StopRules& stop, const RecordedFrame& desired, const FrameSource& next,
                    const ReplayOptions& options, const ReplayProgress& progress) {
  options.validate();
  if (!next) detail::fail("The replay has no frame source.");
  if (needsColour(method) && !desired.frame.hasColour())
    detail::fail("Method ", method.name, " (", method.stageNames(),
                 ") reads colour planes and the desired frame is grey: replay a colour camera's frames, or pick a "
                 "grey method.");
  Servo servo(method, camera, width, height, stop);
  try {
    servo.setDesired(desired.frame);
  } catch (const InvalidArgument& e) {
    detail::fail("The desired frame: ", e.what());
  }
  ReplayResult out;
  out.method = method.name;
  out.constant_z = desired.frame.constant_z;

  // A second feature per unweighted stage, stepped on nothing, to read the
  // normal equations of the frames that have poses.
  std::vector<std::unique_ptr<ServoFeature>> probes;
  for (const Stage& s : method.stages) {
    std::unique_ptr<ServoFeature> p;
    if (unweighted(s)) {
      p = makeFeature(s, camera, width, height);
      p->setDesired(desired.frame);
    }
    probes.push_back(std::move(p));
  }
  auto probe = [&](int stage, const Frame& f) {
    ServoFeature* p = probes[static_cast<std::size_t>(stage)].get();
    return p ? std::optional<NormalEquations>(p->evaluate(f)) : std::nullopt;
  };
  std::optional<Evaluated> previous;

  RecordedFrame f;
  for (int k = 0; next(k, f); ++k) {
    ReplayRecord r;
    r.frame = k;
    r.number = f.number >= 0 ? f.number : k;
    if (servo.finished()) {
      if (!options.restart) {
        out.ended_early = true;
        break;
      }
      servo.setDesired(desired.frame);
      r.restarted = true;
      ++out.restarts;
    }
    try {
      r.step = servo.step(f.frame);
    } catch (const InvalidArgument& e) {
      detail::fail("Frame ", k, f.number >= 0 ? " (number " + std::to_string(f.number) + ")" : std::string(), ": ",
                   e.what());
    }
    if (f.cMo && desired.cMo) {
      // docs/replay.md [goal-angle]: the desired camera in this camera's frame.
      const Pose cMcd = *f.cMo * desired.cMo->inverse();
      const Vector6d xi = logSE3(cMcd);
      r.to_goal = poseError(cMcd);
      r.goal_twist = xi;
      Vector6d scaled = xi;
      scaled.head<3>() /= out.constant_z;
      if (scaled.norm() > options.min_goal_distance) {
        r.angle_deg = twistAngleDeg(r.step.velocity, xi, out.constant_z);
        r.translation_angle_deg = angleDeg(r.step.velocity.head<3>(), xi.head<3>());
        r.rotation_angle_deg = angleDeg(r.step.velocity.tail<3>(), xi.tail<3>());
      }
    }
    out.records.push_back(r);
    if (f.cMo) {
      // docs/replay.md [predicted-change]: the previous frame's stage, at this frame.
      std::optional<NormalEquations> here = probe(r.step.stage, f.frame);
      if (previous) {
        const std::optional<NormalEquations> then =
            previous->stage == r.step.stage ? here : probe(previous->stage, f.frame);
        const Vector6d xi = logSE3(previous->cMo * f.cMo->inverse());
        ReplayRecord& before = out.records[previous->record];
        before.predicted_change = 2 * previous->ne.g.dot(xi) + xi.dot(previous->ne.H * xi);
        before.measured_change = then->sum_squared_error - previous->ne.sum_squared_error;
      }
      previous.reset();
      if (here) previous = Evaluated{r.step.stage, *here, *f.cMo, out.records.size() - 1};
    } else {
      previous.reset();
    }
    if (progress) progress(out.records.back());
  }
  return out;
}

int ReplayResult::angleCount() const {
  return static_cast<int>(std::count_if(records.begin(), records.end(), [](const ReplayRecord& r) { return r.angle_deg.has_value(); }));
}

std::optional<double> ReplayResult::medianAngleDeg() const {
  std::vector<double> a;
  for (const ReplayRecord& r : records)
    if (r.angle_deg) a.push_back(*r.angle_deg);
  if (a.empty()) return std::nullopt;
  std::sort(a.begin(), a.end());
  const std::size_t n = a.size();
  return n % 2 ? a[n / 2] : 0.5 * (a[n / 2 - 1] + a[n / 2]);
}

int ReplayResult::anglesBelow90() const {
  return static_cast<int>(
      std::count_if(records.begin(), records.end(), [](const ReplayRecord& r) { return r.angle_deg && *r.angle_deg < 90; }));
}

int ReplayResult::changeCount() const {
  return static_cast<int>(std::count_if(records.begin(), records.end(),
                                        [](const ReplayRecord& r) { return r.predicted_change && r.measured_change; }));
}

std::optional<double> ReplayResult::changeCorrelation() const {
  std::vector<double> p, m;
  for (const ReplayRecord& r : records)
    if (r.predicted_change && r.measured_change) {
      p.push_back(*r.predicted_change);
      m.push_back(*r.measured_change);
    }
  if (p.size() < 3) return std::nullopt;
  const auto n = static_cast<double>(p.size());
  double mp = 0, mm = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mp += p[i] / n;
    mm += m[i] / n;
  }
  double spp = 0, smm = 0, spm = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    spp += (p[i] - mp) * (p[i] - mp);
    smm += (m[i] - mm) * (m[i] - mm);
    spm += (p[i] - mp) * (m[i] - mm);
  }
  if (!(spp > 0 && smm > 0)) return std::nullopt;
  return spm / std::sqrt(spp * smm);
}

int ReplayResult::changeSignsAgree() const {
  return static_cast<int>(std::count_if(records.begin(), records.end(), [](const ReplayRecord& r) {
    return r.predicted_change && r.measured_change && (*r.predicted_change > 0) == (*r.measured_change > 0) &&
           (*r.predicted_change < 0) == (*r.measured_change < 0);
  }));
}

std::optional<double> medianDepth(const DepthView& depth) {
  std::vector<float> z;
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const float d = depth(u, v);
      if (d > 0 && std::isfinite(d)) z.push_back(d);
    }
  if (z.empty()) return std::nullopt;
  return detail::rankMedian(z);
}

}  // namespace histvs

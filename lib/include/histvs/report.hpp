#pragma once
// Reports as JSON and CSV: every option of a method and a servo, the
// summary of a run and its trajectory, and a replay (replay.hpp) as
// `histvs replay` writes it and histvs.replay returns it (docs/replay.md).
// The public headers that need nlohmann::json are this one and
// method_file.hpp; the features and the servo do not.
#include <string>

#include <nlohmann/json.hpp>

#include "histvs/method.hpp"
#include "histvs/replay.hpp"
#include "histvs/servo.hpp"
#include "histvs/servo_loop.hpp"

namespace histvs {

nlohmann::json toJson(const DepthEdgeOptions& o);
nlohmann::json toJson(const HistogramServoOptions& o);
nlohmann::json toJson(const PhotometricServoOptions& o);
nlohmann::json toJson(const ZnccServoOptions& o);
nlohmann::json toJson(const OrientationServoOptions& o);
nlohmann::json toJson(const MutualInformationServoOptions& o);
nlohmann::json toJson(const ColourServoOptions& o);
nlohmann::json toJson(const Stage& s);
nlohmann::json toJson(const ControlOptions& o);
nlohmann::json toJson(const SwitchRule& r);
nlohmann::json toJson(const Method& m);
nlohmann::json toJson(const StopRules& r);
nlohmann::json toJson(const LoopOptions& o);
nlohmann::json toJson(const VelocityLimits& l);  // a bound per component, null where none
nlohmann::json toJson(const RobotModel& r);
// The servo's set-up and state: method (or stage names), law, rules,
// current stage, status and the iterations at which stages switched.
nlohmann::json toJson(const Servo& s);
// The summary without its records (trajectoryCsv has those).
nlohmann::json toJson(const ServoSummary& s);

// One row per iteration: iteration, time, velocity, feature error, true pose
// error (-1 when unknown), step time, stage, status.
std::string trajectoryCsv(const ServoSummary& s);

// A replay's summary: method, constant Z, frames, restarts, how many frames ended
// in each status, the events (every status but running, with its frame and
// sentence), and, where poses were given, the median angle to the goal and
// the predicted against the measured changes (null when there are none).
nlohmann::json toJson(const ReplayResult& r);

// One row per frame: frame (the replay's index), number (the recording's),
// status, stage, iteration, restarted, feature error, the velocity, and (empty when unknown) the distance to the goal,
// the angles to it and the predicted and measured changes of |e|^2.
std::string replayCsv(const ReplayResult& r);

}  // namespace histvs

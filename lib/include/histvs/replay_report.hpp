#pragma once
// A replay (replay.hpp) as JSON and CSV: what `histvs replay` writes and
// histvs.replay returns (docs/replay.md).
#include <string>

#include <nlohmann/json.hpp>

#include "histvs/replay.hpp"

namespace histvs {

// The summary: method, constant Z, frames, restarts, how many frames ended
// in each status, the events (every status but running, with its frame and
// sentence), and, where poses were given, the median angle to the goal and
// the predicted against the measured changes (null when there are none).
nlohmann::json toJson(const ReplayResult& r);

// One row per frame: frame (the replay's index), number (the recording's),
// status, stage, iteration, restarted, feature error, the velocity, and (empty when unknown) the distance to the goal,
// the angles to it and the predicted and measured changes of |e|^2.
std::string replayCsv(const ReplayResult& r);

}  // namespace histvs

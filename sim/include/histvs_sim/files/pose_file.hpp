#pragma once
// Camera poses recorded beside a sequence (docs/replay.md): text files of
// whitespace-separated numbers, as ViSP writes them. A pose is 16 numbers
// (a 4 x 4 homogeneous matrix, row by row: vpHomogeneousMatrix::save and
// the Castle-simu sequence's CameraPose/Camera_001.txt), 12 (its first three
// rows) or 6 (tx ty tz in metres, theta-u in radians: vpPoseVector::save).
#include <string>
#include <vector>

#include "histvs/pose.hpp"

namespace histvs::sim {

// The one pose a file holds. Throws InvalidArgument naming the file when it
// cannot be read, holds another count of numbers, a non-number, a last row
// other than (0, 0, 0, 1), or a rotation that is not orthonormal to 1e-4
// (recorded poses are often single precision; within that it is
// re-orthonormalised).
Pose loadPoseFile(const std::string& path);

// One pose per line (16, 12 or 6 numbers; empty lines and lines starting
// with '#' are skipped), in the order of the lines. Throws as loadPoseFile,
// naming the line.
std::vector<Pose> loadPoseList(const std::string& path);

// The pose of 16, 12 or 6 numbers; `where` names them in the message.
Pose poseFromNumbers(const std::vector<double>& numbers, const std::string& where);

}  // namespace histvs::sim

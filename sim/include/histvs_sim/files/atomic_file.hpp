#pragma once
// Output files appear whole or not at all: written to a temporary file in
// the same directory, synced to the disk, then renamed over the target
// (atomic on POSIX) and the directory synced, so that neither an interrupted
// run nor a crash of the machine leaves a truncated report.
#include <opencv2/core/mat.hpp>
#include <string>
#include <string_view>

namespace histvs::sim {

// Throws ResourceError naming the path and the system's reason when the file
// cannot be written (a full disk, a read-only folder, ...); the target is
// then untouched and no temporary file is left.
void writeFileAtomic(const std::string& path, std::string_view contents);
// PNG (or any format OpenCV encodes, from the extension).
void writeImageAtomic(const std::string& path, const cv::Mat& image);
// Syncs a directory's entries (the renames and creations done in it) to the
// disk; throws ResourceError naming it when it cannot.
void syncDirectory(const std::string& dir);

}  // namespace histvs::sim

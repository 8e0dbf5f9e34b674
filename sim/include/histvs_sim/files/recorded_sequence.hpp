#pragma once
// A recorded sequence on disk (docs/replay.md): images from a printf
// pattern (Images/Image_%04d.pgm), a folder or a video, and optionally a
// depth map and a camera pose per frame, loaded one frame at a time as the
// library's RecordedFrame (histvs/replay.hpp).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "histvs/camera.hpp"
#include "histvs/replay.hpp"
#include "histvs_sim/render/texture.hpp"

namespace histvs::sim {

struct SequenceOptions {
  // Exactly one of: a printf pattern with one integer conversion (%d,
  // %04d, ...), a folder of image files (taken in name order), a video file.
  std::string images;
  std::string video;
  // Which frames, by number: a pattern's number in the file name, a
  // folder's position in name order (from 0), a video's frame (from 0).
  // first -1: a pattern's first number that exists (0 or 1), else 0; last
  // -1: the last frame there is.
  int first = -1;
  int last = -1;
  int step = 1;
  // Read the frames in colour (R, G, B planes; the grey image is their luma).
  bool colour = false;
  // A printf pattern of depth maps numbered as the images (empty: none),
  // of the images' size: "auto" reads 16-bit PNG or TIFF and raw float32
  // (histvs/io/depth_map_file.hpp) by extension, and a .bin whose header and length say
  // so as ViSP's (visp_depth_file.hpp); "png16", "float32" and "visp-bin"
  // name the format. depth_scale: metres per unit (0: the format's default).
  std::string depth;
  std::string depth_format = "auto";
  double depth_scale = 0;
  // A depth camera beside the image camera: its intrinsics (default: the
  // image camera's) and its pose in the image camera's frame; the maps are
  // then registered into the image camera (histvs/depth_registration.hpp).
  // None: the maps are the image's own.
  std::optional<CameraParameters> depth_camera;
  std::optional<Pose> colour_M_depth;
  // A printf pattern of pose files numbered as the images, or one file with
  // a pose per line, one line per frame of the whole sequence from its first
  // (pose_file.hpp). They are cMo (the scene's frame in the camera frame)
  // unless poses_wMc, the camera's pose in the world.
  std::string poses;
  bool poses_wMc = false;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
};

// One frame with its own buffers.
struct LoadedFrame {
  int number = 0;
  cv::Mat image;        // CV_8UC1
  cv::Mat depth;        // CV_32FC1 metres in the image's pixels; empty without depth maps
  ColourPlanes colour;  // with SequenceOptions::colour
  std::optional<Pose> cMo;
  // The frame as the library reads it, on these buffers.
  RecordedFrame view(double constant_z) const;
};

class RecordedSequence {
 public:
  // Finds the frames (decoding a video once to count them) and checks that
  // the files exist. Throws InvalidArgument naming what is missing or bad.
  RecordedSequence(const SequenceOptions& options, const CameraParameters& camera);
  ~RecordedSequence();
  RecordedSequence(const RecordedSequence&) = delete;
  RecordedSequence& operator=(const RecordedSequence&) = delete;

  const SequenceOptions& options() const { return options_; }
  // The frame numbers, in order, after first, last and step.
  const std::vector<int>& numbers() const { return numbers_; }
  // The image size (the first frame's; every frame must have it).
  int width() const { return width_; }
  int height() const { return height_; }
  // Where frame `number` comes from, for messages and reports; throws
  // InvalidArgument for a number the sequence does not have.
  std::string source(int number) const;
  // The frame numbers of the whole sequence are first()..first() + count() - 1.
  int first() const { return base_; }
  int count() const { return count_; }
  // Frame `number` (any frame of the sequence, not only numbers()): its
  // image, depth and pose. Reading a video backwards reopens it.
  LoadedFrame load(int number);
  // A frame from files of its own (a desired image recorded apart): depth
  // and pose paths may be empty; the depth read and registered as the
  // sequence's.
  LoadedFrame loadFiles(const std::string& image, const std::string& depth, const std::string& pose) const;

 private:
  void checkNumber(int number) const;
  cv::Mat loadDepth(const std::string& path, int width, int height) const;
  void readImage(const std::string& path, LoadedFrame& out) const;
  void readVideoFrame(int number, LoadedFrame& out);
  std::string patternPath(const std::string& pattern, int number) const;

  SequenceOptions options_;
  CameraParameters camera_;
  std::vector<int> numbers_;
  std::vector<std::string> folder_;  // a folder's files in name order
  int base_ = 0;                     // the first number of the whole sequence
  int count_ = 0;                    // frames in the whole sequence
  int width_ = 0, height_ = 0;
  std::vector<Pose> pose_list_;
  struct Video;
  std::unique_ptr<Video> video_;
};

}  // namespace histvs::sim

#include "histvs_sim/files/recorded_sequence.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "histvs/depth_registration.hpp"
#include "histvs/error.hpp"
#include "histvs/io/depth_map_file.hpp"
#include "histvs_sim/files/pose_file.hpp"
#include "histvs_sim/files/visp_depth_file.hpp"

namespace histvs::sim {

namespace fs = std::filesystem;

namespace {

// A printf pattern with exactly one integer conversion (%d, %4d, %04d; %%
// is a literal %), split around it.
struct Pattern {
  std::string prefix, suffix;
  int width = 0;
  bool zero = false;
};

Pattern parsePattern(const std::string& option, const std::string& text) {
  Pattern p;
  bool found = false;
  std::string* part = &p.prefix;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      *part += text[i];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '%') {
      *part += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    const bool zero = j < text.size() && text[j] == '0';
    std::string digits;
    while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) digits += text[j++];
    if (j >= text.size() || (text[j] != 'd' && text[j] != 'i' && text[j] != 'u') || digits.size() > 2 || found)
      detail::fail("Option ", option, " must be a file pattern with one integer conversion (%d, %04d, ...), got '",
                   text, "'.");
    found = true;
    p.zero = zero;
    p.width = digits.empty() ? 0 : std::stoi(digits);
    part = &p.suffix;
    i = j;
  }
  if (!found)
    detail::fail("Option ", option, " must be a file pattern with one integer conversion (%d, %04d, ...), got '", text,
                 "'.");
  return p;
}

std::string expand(const Pattern& p, int number) {
  std::string n = std::to_string(number);
  if (static_cast<int>(n.size()) < p.width) n.insert(0, static_cast<std::size_t>(p.width) - n.size(), p.zero ? '0' : ' ');
  return p.prefix + n + p.suffix;
}

bool isFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

bool isImageName(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* x : {".png", ".pgm", ".ppm", ".pnm", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp"})
    if (e == x) return true;
  return false;
}

void toFrame(const cv::Mat& bgr, bool colour, LoadedFrame& out) {
  if (bgr.channels() == 1) {
    out.image = bgr.clone();
    if (colour) out.colour = {out.image, out.image, out.image};
    return;
  }
  cv::Mat planes[3];
  cv::split(bgr, planes);
  if (!colour) {
    cv::cvtColor(bgr, out.image, cv::COLOR_BGR2GRAY);
    return;
  }
  out.colour = {planes[2], planes[1], planes[0]};
  lumaOf(out.colour, out.image);
}

}  // namespace

struct RecordedSequence::Video {
  cv::VideoCapture capture;
  int next = 0;  // the number of the frame the next read returns
};

void SequenceOptions::validate() const {
  if (images.empty() == video.empty())
    detail::fail("A recorded sequence needs exactly one of images (a file pattern or a folder) and video.");
  if (!images.empty() && images.find('%') != std::string::npos) parsePattern("--images", images);
  if (step < 1) detail::fail("The frame step must be at least 1, got ", step, ".");
  if (first < -1) detail::fail("The first frame must be a frame number (0 or more), got ", first, ".");
  if (last < -1 || (last >= 0 && first >= 0 && last < first))
    detail::fail("The last frame must be at least the first (", first, "), got ", last, ".");
  if (!depth.empty()) parsePattern("--depth", depth);
  if (depth_format != "auto" && depth_format != "png16" && depth_format != "float32" && depth_format != "visp-bin")
    detail::fail("The depth format must be auto, png16, float32 or visp-bin, got '", depth_format, "'.");
  if (!(std::isfinite(depth_scale) && depth_scale >= 0))
    detail::fail("The depth scale must be finite and positive (metres per unit), got ", depth_scale, ".");
  if ((depth_camera || colour_M_depth) && depth.empty())
    detail::fail("A depth camera or its extrinsics are given without depth maps (--depth).");
  if (depth_camera) depth_camera->validate();
  if (!poses.empty() && poses.find('%') != std::string::npos) parsePattern("--poses", poses);
}

RecordedSequence::RecordedSequence(const SequenceOptions& options, const CameraParameters& camera)
    : options_(options), camera_(camera) {
  options_.validate();
  camera_.validate();
  const SequenceOptions& o = options_;
  int first_number = 0, end = 0;  // the first frame to replay by default, and one past the last frame
  if (!o.video.empty()) {
    if (!isFile(o.video)) detail::fail("Video '", o.video, "' does not exist or is not a file.");
    video_ = std::make_unique<Video>();
    if (!video_->capture.open(o.video) || !video_->capture.isOpened())
      detail::fail("Video '", o.video, "' cannot be opened by OpenCV's video decoders.");
    while (video_->capture.grab()) ++count_;
    if (count_ == 0) detail::fail("Video '", o.video, "' holds no frame OpenCV can decode.");
    video_->capture.release();
    video_->next = count_;  // reopened by the first read
    end = count_;
  } else if (o.images.find('%') != std::string::npos) {
    const Pattern p = parsePattern("--images", o.images);
    base_ = isFile(expand(p, 0)) ? 0 : isFile(expand(p, 1)) ? 1 : o.first;
    if (base_ < 0)
      detail::fail("No image '", expand(p, 0), "' nor '", expand(p, 1), "' for the first frame of pattern '", o.images,
                   "'; give --first.");
    first_number = o.first >= 0 ? o.first : base_;
    if (!isFile(expand(p, first_number)))
      detail::fail("No image '", expand(p, first_number), "' for frame ", first_number, " of pattern '", o.images, "'.");
    end = first_number;
    while (isFile(expand(p, end))) ++end;
    if (o.last >= end)
      detail::fail("No image '", expand(p, end), "' for frame ", end, " of pattern '", o.images, "' (--last ", o.last,
                   ").");
    count_ = end - base_;
  } else {
    std::error_code ec;
    if (!fs::is_directory(o.images, ec))
      detail::fail("Images '", o.images, "' is neither a folder nor a file pattern with an integer conversion (%04d).");
    for (const fs::directory_entry& e : fs::directory_iterator(o.images, ec))
      if (e.is_regular_file() && isImageName(e.path())) folder_.push_back(e.path().string());
    std::sort(folder_.begin(), folder_.end());
    if (folder_.empty()) detail::fail("Folder '", o.images, "' holds no image file (.png, .pgm, .jpg, ...).");
    count_ = end = static_cast<int>(folder_.size());
  }
  const int from = o.first >= 0 ? o.first : first_number;
  const int to = o.last >= 0 ? std::min(o.last + 1, end) : end;
  if (from >= end) detail::fail("The first frame ", from, " is past the sequence's last, ", end - 1, ".");
  if (o.last >= end) detail::fail("The last frame ", o.last, " is past the sequence's last, ", end - 1, ".");
  for (int n = from; n < to; n += o.step) numbers_.push_back(n);
  if (!o.poses.empty() && o.poses.find('%') == std::string::npos) {
    if (!isFile(o.poses)) detail::fail("Pose file '", o.poses, "' does not exist or is not a file.");
    pose_list_ = loadPoseList(o.poses);
  }
  const LoadedFrame f = load(numbers_.front());
  width_ = f.image.cols;
  height_ = f.image.rows;
}

RecordedSequence::~RecordedSequence() = default;

std::string RecordedSequence::patternPath(const std::string& pattern, int number) const {
  return expand(parsePattern("--images", pattern), number);
}

void RecordedSequence::checkNumber(int number) const {
  if (number < base_ || number >= base_ + count_)
    detail::fail("Frame ", number, " is not in the sequence, whose frames are ", base_, "..", base_ + count_ - 1, ".");
}

std::string RecordedSequence::source(int number) const {
  checkNumber(number);
  if (video_) return options_.video + " frame " + std::to_string(number);
  if (!folder_.empty()) return folder_[static_cast<std::size_t>(number)];
  return patternPath(options_.images, number);
}

void RecordedSequence::readImage(const std::string& path, LoadedFrame& out) const {
  if (options_.colour) {
    out.colour = loadColourTexture(path);
    lumaOf(out.colour, out.image);
  } else {
    out.image = loadTexture(path);
  }
}

void RecordedSequence::readVideoFrame(int number, LoadedFrame& out) {
  if (number >= count_) detail::fail("Video '", options_.video, "' has ", count_, " frames; frame ", number, " is past its end.");
  Video& v = *video_;
  if (number < v.next || !v.capture.isOpened()) {
    v.capture.release();
    if (!v.capture.open(options_.video)) detail::fail("Video '", options_.video, "' cannot be reopened.");
    v.next = 0;
  }
  for (; v.next < number; ++v.next)
    if (!v.capture.grab()) detail::fail("Video '", options_.video, "' ended before frame ", number, ".");
  cv::Mat bgr;
  if (!v.capture.read(bgr) || bgr.empty()) detail::fail("Video '", options_.video, "' frame ", number, " cannot be decoded.");
  ++v.next;
  toFrame(bgr, options_.colour, out);
}

cv::Mat RecordedSequence::loadDepth(const std::string& path, int w, int h) const {
  std::string format = options_.depth_format;
  if (format == "auto") {
    std::string e = fs::path(path).extension().string();
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    format = e == ".bin" && isVispDepthFile(path) ? "visp-bin" : "standard";
  }
  cv::Mat raw = format == "visp-bin" ? loadVispDepthFile(path, options_.depth_scale, w, h)
                                     : io::readDepthMap(path, io::DepthMapFormat{options_.depth_scale, 0, 0}, w, h);
  if (!options_.colour_M_depth) return raw;
  std::vector<float> out;
  registerDepthMap(DepthView(raw.ptr<float>(), raw.cols, raw.rows, static_cast<std::ptrdiff_t>(raw.step1())),
                   options_.depth_camera.value_or(camera_), *options_.colour_M_depth, camera_, raw.cols, raw.rows, out);
  return cv::Mat(raw.rows, raw.cols, CV_32FC1, out.data()).clone();
}

LoadedFrame RecordedSequence::load(int number) {
  checkNumber(number);
  LoadedFrame f;
  f.number = number;
  const std::string where = source(number);
  try {
    if (video_)
      readVideoFrame(number, f);
    else
      readImage(where, f);
    if (width_ && (f.image.cols != width_ || f.image.rows != height_))
      detail::fail("the image is ", f.image.cols, " x ", f.image.rows, " but the sequence's first is ", width_, " x ",
                   height_, ".");
    if (!options_.depth.empty())
      f.depth = loadDepth(expand(parsePattern("--depth", options_.depth), number), f.image.cols, f.image.rows);
    if (!options_.poses.empty()) {
      Pose p;
      if (options_.poses.find('%') != std::string::npos) {
        p = loadPoseFile(expand(parsePattern("--poses", options_.poses), number));
      } else {
        const int line = number - base_;
        if (line < 0 || line >= static_cast<int>(pose_list_.size()))
          detail::fail("pose file '", options_.poses, "' holds ", pose_list_.size(), " poses and this frame needs pose ",
                       line + 1, ".");
        p = pose_list_[static_cast<std::size_t>(line)];
      }
      f.cMo = options_.poses_wMc ? p.inverse() : p;
    }
  } catch (const InvalidArgument& e) {
    detail::fail("Frame ", number, " (", where, "): ", e.what());
  }
  return f;
}

LoadedFrame RecordedSequence::loadFiles(const std::string& image, const std::string& depth, const std::string& pose) const {
  LoadedFrame f;
  f.number = -1;
  readImage(image, f);
  if (f.image.cols != width_ || f.image.rows != height_)
    detail::fail("The desired image '", image, "' is ", f.image.cols, " x ", f.image.rows, " but the sequence's are ",
                 width_, " x ", height_, ".");
  if (!depth.empty()) f.depth = loadDepth(depth, width_, height_);
  if (!pose.empty()) {
    const Pose p = loadPoseFile(pose);
    f.cMo = options_.poses_wMc ? p.inverse() : p;
  }
  return f;
}

RecordedFrame LoadedFrame::view(double constant_z) const {
  RecordedFrame r;
  r.frame.image = GreyView(image.ptr<std::uint8_t>(), image.cols, image.rows, static_cast<std::ptrdiff_t>(image.step1()));
  if (!depth.empty())
    r.frame.depth_map = DepthView(depth.ptr<float>(), depth.cols, depth.rows, static_cast<std::ptrdiff_t>(depth.step1()));
  r.frame.constant_z = constant_z;
  for (std::size_t c = 0; c < 3; ++c)
    if (!colour[c].empty())
      r.frame.colour[c] =
          GreyView(colour[c].ptr<std::uint8_t>(), colour[c].cols, colour[c].rows, static_cast<std::ptrdiff_t>(colour[c].step1()));
  r.cMo = cMo;
  r.number = number;
  return r;
}

}  // namespace histvs::sim

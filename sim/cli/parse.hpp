#pragma once
// Parsing of the CLI's compound values; each throws InvalidArgument with a
// sentence naming the option and the bad text.
#include <string>
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/method.hpp"
#include "histvs/pose.hpp"

namespace histvs::cli {

// The largest pose and image the options accept.
constexpr double kMaxPoseTranslation_m = 1000;
constexpr double kMaxPoseRotation_deg = 360;
constexpr long long kMaxImagePixels = 8192LL * 4096;

// "tx,ty,tz,rx,ry,rz": metres and degrees, the translation at most
// kMaxPoseTranslation_m and the rotation angle kMaxPoseRotation_deg; returns
// metres and radians.
Vector6d parsePose(const std::string& option, const std::string& text);
// "WxH" as integers or reals.
std::pair<int, int> parseIntSize(const std::string& option, const std::string& text);
// "WxH" of an image: parseIntSize, at most kMaxImagePixels pixels.
std::pair<int, int> parseImageSize(const std::string& option, const std::string& text);
std::pair<double, double> parseRealSize(const std::string& option, const std::string& text);
// "x,y": two finite reals of any sign.
std::pair<double, double> parseRealPair(const std::string& option, const std::string& text);
// "x,y,z": three finite reals of any sign.
Eigen::Vector3d parsePoint(const std::string& option, const std::string& text);
// Per-component bounds of a twist: "T,R" (the three translations, the
// three rotations), six values, or "visp" (vpRobot's 0.2 m/s, 0.7 rad/s);
// each positive. `units` names them in messages.
Vector6d parseBounds(const std::string& option, const std::string& text, const char* units);
// The items with `separator` between them, for help texts and messages.
std::string join(const std::vector<std::string>& items, const char* separator);
// "px,py,u0,v0".
CameraParameters parseCamera(const std::string& option, const std::string& text);

// The help of --set, and the method with each "PLACE=VALUE" of `assignments`
// set in turn (histvs::withOption).
extern const char* const kSetHelp;
Method withOptions(const std::string& option, Method m, const std::vector<std::string>& assignments);

}  // namespace histvs::cli

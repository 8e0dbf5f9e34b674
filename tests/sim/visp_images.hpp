#pragma once
// Where Debian's visp-images-data puts the recorded sequences the replay
// suites read (tests skip what is not installed).
#include <string>

namespace histvs::test {

const std::string kVispImages = "/usr/share/visp-images-data/ViSP-images";
const std::string kCastle = kVispImages + "/mbt-depth/Castle-simu";
const std::string kCube = kVispImages + "/video/cube.mpeg";

}  // namespace histvs::test

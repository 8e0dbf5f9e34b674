#pragma once
// Textures for the simulated scenes: an image file, the Klimt photograph
// shipped by Debian's visp-images-data (the default, as in ViSP's
// photometric examples), or a built-in procedural texture.
#include <opencv2/core/mat.hpp>
#include <string>

namespace histvs::sim {

// Path of Klimt.pgm when visp-images-data is installed, else empty.
std::string defaultTexturePath();

// An 8-bit grey texture from a file; throws InvalidArgument naming the path
// when it cannot be read.
cv::Mat loadTexture(const std::string& path);

// A deterministic, band-limited texture with structure at several scales
// (sums of random sinusoids and blobs), 8-bit grey.
cv::Mat proceduralTexture(int width = 640, int height = 480, unsigned seed = 1);

// The default texture (Klimt) or, when it is not installed, the procedural one.
cv::Mat defaultTexture();

}  // namespace histvs::sim

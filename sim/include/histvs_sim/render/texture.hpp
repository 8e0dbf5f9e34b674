#pragma once
// Textures for the simulated scenes: an image file, the Klimt photograph
// shipped by Debian's visp-images-data (the default, as in ViSP's
// photometric examples), or a built-in procedural texture.
#include <array>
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

// A colour texture as three 8-bit planes, R, G and B, of one size.
using ColourPlanes = std::array<cv::Mat, 3>;

// Path of Klimt.ppm (the colour Klimt) when visp-images-data is installed, else empty.
std::string defaultColourTexturePath();

// The colour planes of an image file (a grey file gives three equal
// planes); throws InvalidArgument naming the path, as loadTexture does.
ColourPlanes loadColourTexture(const std::string& path);

// proceduralTexture(width, height, seed) as the brightness, tinted by two
// smooth independent fields of the same kind (seeds seed + 1 and seed + 2)
// that move red against green and blue against yellow by up to 40 levels:
// colour with structure at several scales, deterministic.
ColourPlanes proceduralColourTexture(int width = 640, int height = 480, unsigned seed = 1);

// The colour Klimt or, when it is not installed, the procedural colour texture.
ColourPlanes defaultColourTexture();

// The grey image of colour planes: OpenCV's luma, 0.299 R + 0.587 G +
// 0.114 B, rounded. Reuses `out` when its size fits.
void lumaOf(const ColourPlanes& planes, cv::Mat& out);

}  // namespace histvs::sim

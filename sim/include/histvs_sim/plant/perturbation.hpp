#pragma once
// What the world does to the images that the servo's model leaves out: an
// occluder that enters the view, a change of lighting, sensor noise, a
// point light and its shadows, motion blur. The first three are
// applied to the rendered current image from a chosen iteration on
// (never to the desired image, recorded beforehand), deterministically for
// a seed, so that a study's runs repeat bit for bit. The order is physical:
// the occluder is an object in the scene, the light falls on it too, the
// sensor adds noise, and the result is quantised to 8 bits (rounded and
// clamped to 0..255).
#include <opencv2/core/mat.hpp>

#include "histvs_sim/render/shading.hpp"

namespace histvs::sim {

// A rectangle with the image's aspect ratio covering `area_fraction` of it,
// appearing at `start_iteration` with its centre at `centre` (fractions of
// the image size), then moving by `velocity_px` per iteration for
// `travel_iterations` iterations and staying there (the paper's experiment
// 4). Its face is a uniform grey level, or a procedural texture (grey < 0).
struct Occluder {
  double area_fraction = 0;  // 0: none; up to 1
  int start_iteration = 0;
  double centre_x = 0.5, centre_y = 0.5;
  double velocity_x_px = 0, velocity_y_px = 0;
  int travel_iterations = 0;
  int grey = -1;
  unsigned seed = 11;  // of the procedural face
  void validate() const;
};

// The paper's experiment 4, as the paper-occlusion preset and the study's
// occlusion condition use it: a textured patch of 15% of the image (124 x 93
// px at 320 x 240) that slides in from the right edge from iteration 10, 6 px
// per iteration, and stays once whole (iteration 31).
Occluder paperOccluder();

// I' = gain * I + offset + ramp * (u / (W - 1) - 1/2): a global change of
// exposure and a smooth lighting gradient across the image, from
// `start_iteration` on.
struct Lighting {
  double gain = 1, offset = 0, ramp = 0;
  int start_iteration = 0;
  bool active() const { return gain != 1 || offset != 0 || ramp != 0; }
  void validate() const;
};

// Gaussian noise of `sigma` grey levels per pixel, independent from pixel
// to pixel and frame to frame, drawn from (seed, iteration).
struct SensorNoise {
  double sigma = 0;
  unsigned long long seed = 1;
  void validate() const;
};

// The shutter stays open `exposure_s` seconds before each frame is read,
// while the camera moves: the frame averages `subframes` renders at poses
// spread over the exposure along the camera's last motion (docs/lighting.md
// [motion-blur]). 0: a sharp image.
struct MotionBlur {
  double exposure_s = 0;
  int subframes = 8;
  bool active() const { return exposure_s > 0; }
  void validate() const;
};

// The first three act on the rendered image (applyPerturbations); the
// illumination is given to the renderer, which lights the desired image
// too (the scene is lit, the world's light is no pixel operation); the blur
// is the plant's, which renders the sub-frames.
struct Perturbations {
  Occluder occluder;
  Lighting lighting;
  SensorNoise noise;
  Illumination illumination;
  MotionBlur blur;
  // Whether applyPerturbations has anything to do.
  bool any() const { return occluder.area_fraction > 0 || lighting.active() || noise.sigma > 0; }
  // Throws InvalidArgument naming the bad value.
  void validate() const;
};

// Applies what is active at `iteration` to `image` (CV_8UC1) in place. The
// occluder's face is built on the first call that needs it and kept in
// `face`; later calls allocate nothing. `channel` 1, 2, 3 perturbs the R,
// G or B plane of a colour image: the same occluder and light, and noise
// drawn independently per channel (0: a grey image).
void applyPerturbations(const Perturbations& p, int iteration, cv::Mat& image, cv::Mat& face, int channel = 0);

// The occluder's rectangle in pixels at `iteration` (empty before it enters).
cv::Rect occluderRect(const Occluder& o, int iteration, int width, int height);

}  // namespace histvs::sim

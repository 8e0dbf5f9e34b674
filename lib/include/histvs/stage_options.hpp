#pragma once
// The options of every feature a stage runs (method.hpp's Stage), in one
// header: plain structs and the enums they take, each field with its
// meaning, range and default. The features that read them are declared in
// their own headers (histogram_servo_feature.hpp, ...); method files, the
// reports, the CLI and the bindings write and read these fields
// (lib/src/option_fields.hpp). Each validate() throws InvalidArgument
// naming the first bad field.
#include <cstddef>
#include <type_traits>
#include <variant>
#include <vector>

#include "histvs/names.hpp"
#include "histvs_kernels/types.hpp"

namespace histvs {

using kernels::GradientFilter;
using kernels::JacobianForm;

// The feature a stage runs (method.hpp's Stage); each kind has its options
// struct below, and StageOptions holds one of them, in this order.
enum class StageKind : int {
  histogram,           // the multiple-histogram feature (histogram_servo_feature.hpp)
  photometric,         // the photometric feature (photometric_servo_feature.hpp)
  zncc,                // the zero-mean normalised photometric feature per tile (zncc_servo_feature.hpp)
  orientation,         // gradient-orientation histograms per window (orientation_servo_feature.hpp)
  mutual_information,  // mutual-information servoing, a peer (mutual_information_servo_feature.hpp)
  colour,              // colour or chromaticity histograms per window (colour_servo_feature.hpp)
  combined,            // several of the above stacked in one stage (combined_servo_feature.hpp)
};

// Which kernels a feature runs: the hand-vectorised ones (the default,
// dispatched at run time to the best instruction set the CPU has) or the
// scalar double-precision references they are tested against.
enum class Implementation : int { scalar, simd };

// The weighting windows of a grid (window_layout.hpp).
enum class WindowShape : int {
  cell,      // hard cells, w = 1 (the paper without its kernel)
  gaussian,  // hard cells weighted by a Gaussian centred on the cell (the paper)
  cos2,      // half-overlapping cos^2 windows, zero on the region border (docs/derivation.md [cos2-window])
};

// Which depth the interaction matrices are built with (depth_mode.hpp).
enum class DepthMode : int {
  constant,  // the frame's constant_z everywhere (the paper)
  exact,     // the current frame's depth map
  desired,   // the desired frame's depth map, kept from setDesired
};

// How a depth map is prepared (kernels/depth_edges.hpp, docs/derivation.md
// section 12).
struct DepthEdgeOptions {
  // Pixels within this many pixels of an occlusion edge take the nearest
  // depth there (docs/derivation.md [edge-owner-rule]); 0 turns the rule off.
  // For a map used with its own image: each frame's map, the desired map at
  // the desired image.
  int edge_radius = 1;
  // The same for the desired map used with the current images (the desired
  // mode's select): wider, so that the jump stays on far-surface pixels while
  // the silhouettes are a few pixels from where the desired view saw them
  // (docs/derivation.md [desired-edge-radius]).
  int desired_edge_radius = 6;
  // Neighbouring depths farther apart than this factor are an occlusion edge.
  double edge_ratio = 1.05;
  // A hole (depth 0) takes the largest depth measured within this many
  // pixels, or else counts as empty (docs/derivation.md [depth-holes]).
  int hole_radius = 8;
  void validate() const;
};

// The fields every feature's pass over an image takes, declared once: a
// base of each kind's image options (HistogramGridOptions,
// PhotometricOptions, MutualInformationOptions) or of its stage options
// (ZnccServoOptions, OrientationServoOptions), so that every stage's options
// spell them o.gradient, o.border and o.implementation. Each kind sets its
// own filter and border.
struct ImagePassOptions {
  // Image gradient filter.
  GradientFilter gradient = GradientFilter::central;
  // Pixels left out on each side of the image; a kind may raise it to what
  // its filter needs (its effectiveBorder()).
  int border = 3;
  Implementation implementation = Implementation::simd;
};

// Which depth a feature's interaction matrices are built with, and how a
// depth map is prepared for them (depth_mode.hpp): a base of every stage
// kind's options, spelled o.depth and o.depth_edges.
struct DepthOptions {
  DepthMode depth = DepthMode::constant;
  DepthEdgeOptions depth_edges;  // how the map modes prepare each map
};

// Robust weights on a feature's windows or tiles (docs/derivation.md
// [robust-windows]): Tukey's biweight of each one's distance above the
// median, scaled by the median absolute deviation, so that what an
// occluder, a shadow or a local change of light spoils loses its say
// instead of steering the camera (iteratively reweighted least squares, one
// reweighting per frame). A base of the kinds that weigh windows or tiles
// (histogram, orientation, colour, zncc), spelled o.robust and o.tukey_c.
struct RobustWindowOptions {
  bool robust = false;
  // Tukey's constant, in spreads (1.4826 MAD): a window whose distance lies
  // this many spreads or more above the median weighs nothing.
  double tukey_c = 4.685;
};

// A grid's options; its image pass (gradient filter, used by the spline
// form; border, raised to the filter's reach and to one pixel for the depth
// map's gradient) is the base's.
struct HistogramGridOptions : ImagePassOptions {
  // Windows along u and v (1..16 each). The paper settles on 5 x 5.
  int grid_x = 5;
  int grid_y = 5;
  // Histogram bins Nc (2..256); intensities map to Ibar = I (Nc - 1) / 255.
  int bins = 16;
  // B-spline order; 2 is the hat of the paper. Orders 3 and 4 are reserved
  // for the smoother splines of mutual-information servoing and rejected
  // until they are implemented.
  int spline_order = 2;
  // Window shape: cos2 (docs/derivation.md [cos2-window]) is the default, gaussian the paper's.
  WindowShape window = WindowShape::cos2;
  // Gaussian window standard deviation, as a fraction of the cell size.
  double gaussian_sigma = 0.5;
  // How dp/dr is formed: kernel (docs/derivation.md [kernel-form], measured far closer to the
  // truth) or spline (the paper, through the image gradient).
  JacobianForm jacobian = JacobianForm::kernel;
  // Regularisation of the square roots of the Matusita distance:
  // sqrt(p + sqrt_epsilon) (docs/derivation.md [bin-residuals]); keeps near-empty bins finite.
  double sqrt_epsilon = 1e-6;
  // A window must hold at least this many pixels.
  int min_window_pixels = 64;
  // Worker threads for the per-window pass (1 = the calling thread only).
  // Each window's result is independent of how windows are grouped, so
  // results are identical bit for bit whatever the count.
  int threads = 1;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
  // Border actually used.
  int effectiveBorder() const;
};

// The image pass is the base's: ViSP's vpFeatureLuminance uses its 7-tap
// derivative filter and a 10-pixel border.
struct PhotometricOptions : ImagePassOptions {
  PhotometricOptions() : ImagePassOptions{GradientFilter::visp7, 10, Implementation::simd} {}
  // Interaction from the desired image's gradient (ViSP's default, constant
  // over a run) or from the current one.
  bool interaction_at_desired = true;
  // Threads for the pass. The image is always cut into the same strips and
  // their sums added in order, so the count cannot change a bit.
  int threads = 1;

  void validate() const;
};

// Where the Hessian is taken (docs/derivation.md [mi-hessian-desired]).
enum class MiHessian : int {
  desired,  // at the desired image, once per setDesired (the paper)
  current,  // at each current image
};

// The first-order part of the Hessian (docs/derivation.md [mi-hessian]).
enum class MiHessianForm : int {
  paper,  // sum dp dp^T (1/p_ij - 1/p_i): the paper's eq., and ViSP's template tracker
  exact,  // sum dp dp^T / p_ij - sum_i dp_i dp_i^T / p_i: the derivative of G
};

// The image pass is the base's: the gradient of the spline form, and a
// border raised to the filter's reach (and to one for the depth map's
// gradient in the kernel form).
struct MutualInformationOptions : ImagePassOptions {
  MutualInformationOptions() : ImagePassOptions{GradientFilter::central, 10, Implementation::simd} {}
  // Nc, the bins over 0..255 (2..64); the histograms carry Nc + 2 with the
  // spline's tails. The paper's experiments use 8.
  int bins = 8;
  // B-spline order of the Parzen windows: 3 (quadratic) or 4 (cubic).
  int spline_order = 4;
  // spline: dp/dr through the current image's gradient (the paper);
  // kernel: the derivative moved onto the window weights and the desired
  // image (docs/derivation.md [mi-kernel-form]), which needs windows that
  // vanish on their border (cos2).
  kernels::JacobianForm jacobian = kernels::JacobianForm::spline;
  MiHessian hessian = MiHessian::desired;
  MiHessianForm hessian_form = MiHessianForm::paper;
  // One MI over the whole image (1 x 1, the paper) or the sum of the MI of
  // every window of a grid (docs/derivation.md [mi-windows]).
  int grid_x = 1;
  int grid_y = 1;
  // cell: every pixel weighs one (the paper); cos2: smooth windows;
  // gaussian: cells weighted with sigma half the cell size.
  WindowShape window = WindowShape::cell;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
  int effectiveBorder() const;
};

enum class HistogramLaw : int {
  rho,   // e = (rho_1 .. rho_n), L = L_rho: the paper's law
  bins,  // e = bin residuals sqrt(p) - sqrt(p*), J their Jacobian: Gauss-Newton on sum rho
};

// The grid's options, the depth's and the robust weights' are the bases':
// o.bins, o.gradient, o.depth, o.robust, ... The robust weights (bins law
// only) weigh each window's rows by its Hellinger distance.
struct HistogramServoOptions : HistogramGridOptions, DepthOptions, RobustWindowOptions {
  HistogramLaw law = HistogramLaw::bins;
  // Take the bin-residual Jacobian at the desired image (constant over the
  // run). Undefined for the rho law, whose L_rho vanishes at the goal.
  bool interaction_at_desired = false;

  void validate() const;
};

struct PhotometricServoOptions : PhotometricOptions, DepthOptions {
  // Robust pixel weights: Tukey's biweight of each pixel's error, scaled by
  // the median absolute deviation (at least one grey level), so that
  // occluded or relit pixels lose their say (M-estimation, one reweighting
  // per frame; docs/derivation.md [robust-pixels]). The vectorised
  // implementation runs fused passes that never form L: a check that the
  // last frame's median and MAD still hold (docs/derivation.md
  // [robust-scale-check]), the errors' histogram only when they do not, then
  // the weighted normal equations (docs/benchmarks.md has their cost).
  // Implementation::scalar forms L and e in double, the definition as
  // written.
  bool robust = false;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
};

// The image pass is the base's (visp7, a border of at least the filter's
// reach, 10 pixels by default). The robust weights
// (docs/derivation.md [robust-tile-pixels], [robust-tiles]): pixels whose
// normalised residual lies far from the others' are left out of a second
// pass, then the tiles are weighed (tukey_c); they need valid_low >= 1.
// The depth edges' radii are widened to the filter's reach
// ([photometric-edge]).
struct ZnccServoOptions : ImagePassOptions, DepthOptions, RobustWindowOptions {
  ZnccServoOptions() : ImagePassOptions{GradientFilter::visp7, 10, Implementation::simd} {}
  // Tiles along u and v (1..32 each), equal cells inside the border.
  int tiles_x = 8;
  int tiles_y = 6;
  // L_I from the desired image (constant over the run) or the current one.
  bool interaction_at_desired = false;
  // A tile whose standard deviation (grey levels), in either image, is
  // below this carries no texture to normalise and is left out.
  double min_sigma = 1.0;
  // Pixels whose grey level, in either image, lies outside [valid_low,
  // valid_high] are left out: a saturated pixel does not follow a change of
  // gain and offset, and would pull the goal away.
  int valid_low = 1, valid_high = 254;
  // Remove from each tile a plane a + b u + c v fitted to its grey levels,
  // not only their mean: a lighting gradient across the tile then cancels
  // too (docs/derivation.md [zncc-plane]).
  bool plane = true;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
};

// The image pass is the base's: Sobel, and a border raised to the filter's
// reach plus one (the spline form differentiates the gradient once more).
// The robust weights are on the windows, as the intensity feature's.
struct OrientationServoOptions : ImagePassOptions, DepthOptions, RobustWindowOptions {
  OrientationServoOptions() : ImagePassOptions{GradientFilter::sobel, 3, Implementation::simd} {}
  int grid_x = 5;  // windows along u and v, 1..16
  int grid_y = 5;
  int bins = 12;  // angle bins over the circle, 4..64
  WindowShape window = WindowShape::cos2;
  JacobianForm jacobian = JacobianForm::kernel;
  double sqrt_epsilon = 1e-6;  // sqrt(h + eps) in the residuals
  bool interaction_at_desired = false;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
  int effectiveBorder() const;
};

struct MutualInformationServoOptions : MutualInformationOptions, DepthOptions {};

enum class ColourSpace : int {
  rgb,              // the R, G and B planes: three histogram grids
  rg_chromaticity,  // r = R / (R + G + B) and g = G / (R + G + B), scaled to 0..255: two grids
  hue_saturation,   // hue (a turn over 0..255) and saturation (max - min) / max: two grids
};

// The windows and bins of every plane, as for grey levels, are the grid
// base's; the chromaticity conversion runs with its implementation too.
// The robust weights are on the windows of every plane, a window being one
// plane's histogram in one cell.
struct ColourServoOptions : HistogramGridOptions, DepthOptions, RobustWindowOptions {
  ColourSpace space = ColourSpace::rg_chromaticity;
  // Take the bin-residual Jacobian at the desired image (constant over the run).
  bool interaction_at_desired = false;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
  // Planes per frame: 3 for rgb, 2 for the chromaticity spaces.
  int planes() const { return space == ColourSpace::rgb ? 3 : 2; }
};

enum class FeatureWeighting : int {
  none,
  residual_count,
  desired_trace,
};

// The options of one feature, as their kind's struct: the alternatives are
// in StageKind's order, so a value's index() is its kind.
using FeatureOptions = std::variant<HistogramServoOptions, PhotometricServoOptions, ZnccServoOptions,
                                    OrientationServoOptions, MutualInformationServoOptions, ColourServoOptions>;

// The kind of a feature's options.
inline StageKind kindOf(const FeatureOptions& o) { return static_cast<StageKind>(o.index()); }
// The default options of a kind; throws InvalidArgument for combined, which is no feature of its own.
FeatureOptions featureOptions(StageKind kind);

struct CombinedServoOptions {
  // The features stacked, each with its own options: two or more, each kind once.
  std::vector<FeatureOptions> features;
  FeatureWeighting weighting = FeatureWeighting::desired_trace;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
  // The kinds of the features, in their order.
  std::vector<StageKind> kinds() const;
};

// The options of a stage: one feature's, or a combined stage's; in
// StageKind's order, as FeatureOptions.
using StageOptions = std::variant<HistogramServoOptions, PhotometricServoOptions, ZnccServoOptions,
                                  OrientationServoOptions, MutualInformationServoOptions, ColourServoOptions,
                                  CombinedServoOptions>;

namespace detail {
// The index of T among a variant's alternatives (their count when absent).
template <class T, class V>
struct AlternativeIndex;
template <class T, class... Ts>
struct AlternativeIndex<T, std::variant<Ts...>> {
  static constexpr std::size_t value = [] {
    std::size_t i = 0;
    (void)((std::is_same_v<T, Ts> ? false : (++i, true)) && ...);
    return i;
  }();
};
}  // namespace detail

// The kind whose options struct T is (HistogramServoOptions: histogram, ...).
template <class T>
constexpr StageKind kindOf() {
  constexpr std::size_t i = detail::AlternativeIndex<T, StageOptions>::value;
  static_assert(i < std::variant_size_v<StageOptions>, "not the options struct of a stage kind");
  return static_cast<StageKind>(i);
}

struct Preprocessing {
  double blur_sigma = 0;     // pixels, 0..20; 0: no blur
  bool normalize = false;    // intensity normalisation, applied after the blur
  bool track_light = false;  // light tracking before the normalisation (needs it)
  bool any() const { return blur_sigma > 0 || normalize; }
  void validate() const;
};

}  // namespace histvs

#include "histvs/histogram_grid.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "histvs/parallel.hpp"
#include "histvs_kernels/simd.hpp"
#include "option_fields.hpp"

namespace histvs {

void HistogramGridOptions::validate() const {
  fields::checkRanges(*this);
  if (spline_order == 3 || spline_order == 4)
    detail::fail("B-spline order ", spline_order, " is reserved but not implemented; use spline_order = 2.");
  if (spline_order != 2) detail::fail("B-spline order must be 2, got ", spline_order, ".");
}

int HistogramGridOptions::effectiveBorder() const { return std::max({border, kernels::gradientRadius(gradient), 1}); }

namespace {

WindowLayout makeLayout(const HistogramGridOptions& o, const CameraParameters& cam, int width, int height) {
  o.validate();
  cam.validate();
  if (width <= 0 || height <= 0) detail::fail("Image size must be positive, got ", width, " x ", height, ".");
  const int b = o.effectiveBorder();
  if (width - 2 * b < o.grid_x || height - 2 * b < o.grid_y)
    detail::fail("A ", width, " x ", height, " image with a border of ", b, " pixels has no room for a ", o.grid_x,
                 " x ", o.grid_y, " grid.");
  WindowLayout layout(width, height, b, o.grid_x, o.grid_y, o.window, o.gaussian_sigma);
  for (const kernels::Window& w : layout.windows()) {
    const long pixels = static_cast<long>(w.u_end - w.u_begin) * (w.v_end - w.v_begin);
    if (pixels < o.min_window_pixels)
      detail::fail("A ", o.grid_x, " x ", o.grid_y, " grid on a ", width, " x ", height, " image leaves windows of ",
                   pixels, " pixels, fewer than min_window_pixels = ", o.min_window_pixels, ".");
  }
  return layout;
}

}  // namespace

HistogramGrid::HistogramGrid(const HistogramGridOptions& options, const CameraParameters& camera, int width, int height)
    : options_(options),
      camera_(camera),
      width_(width),
      height_(height),
      layout_(makeLayout(options, camera, width, height)) {
  const int n = layout_.count();
  hist_.setZero(n, options_.bins);
  dhist_.setZero(static_cast<Eigen::Index>(n) * options_.bins, 6);
  weight_sum_.setZero(n);
  table_.assign(static_cast<std::size_t>(n) * options_.bins * kernels::tableColumns(options_.jacobian), 0.0);
  kernels::HistogramPassInput probe;
  probe.image = {nullptr, width, height, width};
  probe.form = options_.jacobian;
  probe.bins = options_.bins;
  const int chunks = std::min(n, options_.threads);
  scratch_.assign(chunks, std::vector<float>(kernels::histogramScratchFloats(probe)));
  probe.windows = layout_.windows().data();
  probe.window_count = n;
  join_.assign(kernels::histogramJoinDoubles(probe, chunks), 0.0);
  ended_.assign(chunks, std::vector<int>(n));
  done_.assign(n, 0);
}

HistogramGrid::~HistogramGrid() = default;
HistogramGrid::HistogramGrid(HistogramGrid&&) noexcept = default;
HistogramGrid& HistogramGrid::operator=(HistogramGrid&&) noexcept = default;

void HistogramGrid::checkImage(const GreyView& image) const {
  if (image.empty()) detail::fail("The image is empty.");
  if (image.width != width_ || image.height != height_)
    detail::fail("The image is ", image.width, " x ", image.height, " but the histogram grid was built for ", width_,
                 " x ", height_, ".");
  if (image.stride < image.width)
    detail::fail("Image stride ", image.stride, " is smaller than its width ", image.width, ".");
}

namespace {

void checkDepth(double z) {
  if (!(std::isfinite(z) && z > 0)) detail::fail("Depth Z must be finite and positive, got ", z, ".");
}

}  // namespace

void HistogramGrid::compute(const GreyView& image, double z) {
  checkImage(image);
  checkDepth(z);
  kernels::HistogramPassInput in;
  in.image = toKernel(image);
  in.depth.constant_z = z;
  run(in);
}

void HistogramGrid::compute(const GreyView& image, const PreparedDepthView& depth) {
  checkImage(image);
  if (depth.empty()) detail::fail("The depth map is empty.");
  if (depth.width() != width_ || depth.height() != height_)
    detail::fail("The depth map is ", depth.width(), " x ", depth.height(), " but the image is ", width_, " x ", height_,
                 ".");
  kernels::HistogramPassInput in;
  in.image = toKernel(image);
  in.depth = {depth.view().data, depth.view().stride, 0.0};
  run(in);
}

void HistogramGrid::compute(const GreyView& image, const DepthView& raw_depth) {
  const DepthEdgeOptions edges;
  compute(image, prepareDepthMap(raw_depth, edges, edges.edge_radius, prepared_, prepare_scratch_));
}

void HistogramGrid::compute(const double* intensities, std::ptrdiff_t stride, double z) {
  if (!intensities) detail::fail("The intensity image is null.");
  if (stride < width_) detail::fail("Intensity stride ", stride, " is smaller than the width ", width_, ".");
  checkDepth(z);
  kernels::HistogramPassInput in;
  in.image = {nullptr, width_, height_, stride};
  in.float_image = intensities;
  in.depth.constant_z = z;
  run(in);
}

void HistogramGrid::run(const kernels::HistogramPassInput& base) {
  kernels::HistogramPassInput in = base;
  in.camera = camera_.intrinsics();
  in.gradient = options_.gradient;
  in.form = options_.jacobian;
  in.bins = options_.bins;
  const int n = layout_.count();
  in.windows = layout_.windows().data();
  in.window_count = n;
  const int bins = options_.bins;
  const int cols = kernels::tableColumns(in.form);
  const std::size_t per_window = static_cast<std::size_t>(bins) * cols;

  // A window's moments do not depend on which other windows share its call
  // or its part (the kernels guarantee it and tests/kernels checks it bit
  // for bit), so the thread count cannot change the result. One part per
  // thread: the vectorised pass shares the work out itself, in runs of equal
  // cost (keeping windows that share their columns together, which it walks
  // as one, and cutting a cos2 window at its split when that balances the
  // runs; histogramPassJoin ends the windows cut). The reference takes
  // consecutive runs of windows. Each chunk turns the windows it ended into
  // bins on its own thread, while their tables are in its caches; the cut
  // ones follow the join.
  const int chunks = static_cast<int>(scratch_.size());
  auto chunk = [&](int c) {
    int* ended = ended_[c].data();
    int count = 0;
    if (options_.implementation == Implementation::simd) {
      count = kernels::histogramPass(in, table_.data(), scratch_[c].data(), c, chunks,
                                     join_.empty() ? nullptr : join_.data(), ended);
    } else {
      const int k0 = n * c / chunks, k1 = n * (c + 1) / chunks;
      kernels::HistogramPassInput part = in;
      part.windows += k0;
      part.window_count = k1 - k0;
      kernels::histogramPassScalar(part, table_.data() + static_cast<std::size_t>(k0) * per_window);
      for (int k = k0; k < k1; ++k) ended[count++] = k;
    }
    for (int i = 0; i < count; ++i) {
      finishWindow(ended[i], in.form);
      done_[ended[i]] = 1;
    }
  };
  parallelFor(options_.threads, chunks, chunk);
  if (options_.implementation == Implementation::simd && !join_.empty())
    kernels::histogramPassJoin(in, table_.data(), join_.data(), chunks);
  for (int k = 0; k < n; ++k) {
    if (!done_[k]) finishWindow(k, in.form);
    done_[k] = 0;
  }
  computed_ = true;
}

// Window k's bins and their Jacobian from its table rows. One division per
// window: a division per value was a tenth of the paper pass at 320 x 240
// (perf).
void HistogramGrid::finishWindow(int k, JacobianForm form) {
  const int bins = options_.bins;
  const int cols = kernels::tableColumns(form);
  const double s = (bins - 1) / 255.0;
  const bool spline = form == JacobianForm::spline;
  const double* t = table_.data() + static_cast<std::size_t>(k) * bins * cols;
  double W = 0;
  for (int i = 0; i < bins; ++i) W += t[i * cols];
  weight_sum_(k) = W;
  const double inv_w = 1.0 / W, ds = spline ? s * inv_w : inv_w;
  for (int i = 0; i < bins; ++i) {
    const double* row = t + i * cols;
    const double* prev = i > 0 ? row - cols : nullptr;
    hist_(k, i) = (row[0] - row[1] + (prev ? prev[1] : 0.0)) * inv_w;
    double* d = dhist_.data() + (static_cast<Eigen::Index>(k) * bins + i) * 6;
    for (int j = 0; j < 6; ++j) {
      // Spline form: the last bin is never a base bin, so its G is zero.
      const double v =
          spline ? (prev ? prev[2 + j] : 0.0) - row[2 + j] : row[2 + j] - row[8 + j] + (prev ? prev[8 + j] : 0.0);
      d[j] = v * ds;
    }
  }
}

}  // namespace histvs

// The features below the servo: the histogram grid (docs/derivation.md
// [histogram], [kernel-form], [spline-form]), the Matusita distance and
// the bin residuals ([matusita] to [bin-residuals]), the photometric
// feature ([photometric-error], [luminance-interaction]) and the normal
// equations every feature hands the law ([normal-equations]). Each pass
// runs with the GIL released; results come back as new NumPy arrays, so
// they stay what they were when the object computes again.
#include "bindings.hpp"
#include "fields.hpp"
#include "histvs/matusita.hpp"
#include "histvs/photometric.hpp"
#include "histvs/texture_coverage.hpp"

namespace histvs::python {

namespace {

using RowsX6 = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

void bindOptions(py::module_& m) {
  py::class_<HistogramGridOptions> g(m, "HistogramGridOptions",
                                     "The windows, bins and Jacobian form of a histogram grid (histogram_grid.hpp).");
  g.def(py::init<>(), "histvs's defaults: 5 x 5 cos2 windows, 16 bins, kernel-form Jacobian.")
      .def("validate", &HistogramGridOptions::validate, "Raises ValueError naming the first bad field.")
      .def("effective_border", &HistogramGridOptions::effectiveBorder,
           "The border actually used (at least the gradient filter's reach).");
  bindFields(g);
  copyable(g);

  py::class_<PhotometricOptions> p(m, "PhotometricOptions", "The photometric feature's filter, border and interaction.");
  p.def(py::init<>(), "ViSP's choices: the 7-tap filter, a 10-pixel border, the interaction at the desired image.")
      .def("validate", &PhotometricOptions::validate, "Raises ValueError naming the first bad field.");
  bindFields(p);
  copyable(p);
}

void bindNormalEquations(py::module_& m) {
  py::class_<NormalEquations> ne(m, "NormalEquations",
                                 "H = L^T L and g = L^T e of a feature, with its error (docs/derivation.md "
                                 "[normal-equations]).");
  ne.def(py::init<>(), "Zero equations.")
      .def_readwrite("H", &NormalEquations::H, "L^T L, 6 x 6.")
      .def_readwrite("g", &NormalEquations::g, "L^T e, 6.")
      .def_readwrite("sum_squared_error", &NormalEquations::sum_squared_error, "|e|^2.")
      .def_readwrite("count", &NormalEquations::count, "Rows of e.")
      .def_readwrite("feature_error", &NormalEquations::feature_error,
                     "What the servo records: sum of rho_k (histograms) or the mean squared intensity error.");
  copyable(ne);
}

void bindHistogramGrid(py::module_& m) {
  py::class_<HistogramGrid>(m, "HistogramGrid",
                            "The multiple-histogram feature of one image: per window, a B-spline-smoothed weighted "
                            "histogram p_k and its derivative dp_k/dr (docs/derivation.md [histogram]).")
      .def(py::init<const HistogramGridOptions&, const CameraParameters&, int, int>(),
           py::arg("options") = HistogramGridOptions{}, py::arg("camera") = CameraParameters{},
           py::arg("width") = 320, py::arg("height") = 240,
           "Lays out the windows; raises ValueError on bad options or a grid that does not fit.")
      .def(
          "compute",
          [](HistogramGrid& g, py::handle image, double z, py::handle depth) {
            const GreyView im = greyView(image, "image", g.width(), g.height());
            if (depth.is_none()) {
              py::gil_scoped_release nogil;
              g.compute(im, z);
            } else {
              const DepthView d = depthView(depth, "depth", g.width(), g.height());
              py::gil_scoped_release nogil;
              g.compute(im, d);
            }
          },
          py::arg("image"), py::arg("z") = 1.0, py::arg("depth") = py::none(),
          "Histograms and their Jacobian of a uint8 image (height, width), at constant depth z or with a float32 "
          "depth map (metres; 0 not measured, +inf nothing there), which is first prepared as the exact depth mode "
          "prepares it (holes filled, occlusion edges given to their surface; docs/usage.md). The arrays are read "
          "in place, never copied.")
      .def(
          "compute_intensities",
          [](HistogramGrid& g, py::handle intensities, double z) {
            const ImageView<double> im = intensityView(intensities, "intensities", g.width(), g.height());
            py::gil_scoped_release nogil;
            g.compute(im.data, im.stride, z);
          },
          py::arg("intensities"), py::arg("z") = 1.0,
          "Histograms of a float64 image of grey levels 0..255 (for derivative checks).")
      .def_property_readonly("options", &HistogramGrid::options, "The options (a copy).")
      .def_property_readonly("camera", &HistogramGrid::camera, "The camera (a copy).")
      .def_property_readonly("width", &HistogramGrid::width, "Image width, pixels.")
      .def_property_readonly("height", &HistogramGrid::height, "Image height, pixels.")
      .def_property_readonly("window_count", &HistogramGrid::windowCount, "Number of windows.")
      .def_property_readonly("bins", &HistogramGrid::bins, "Bins per histogram.")
      .def_property_readonly("computed", &HistogramGrid::computed, "Whether compute has run.")
      .def_property_readonly(
          "windows",
          [](const HistogramGrid& g) {
            py::list out;
            for (const kernels::Window& w : g.layout().windows())
              out.append(py::make_tuple(w.u_begin, w.u_end, w.v_begin, w.v_end));
            return out;
          },
          "Each window's pixel rectangle (u_begin, u_end, v_begin, v_end), ends excluded.")
      .def_property_readonly(
          "histograms", [](const HistogramGrid& g) { return Eigen::MatrixXd(g.histograms()); },
          "p_k(i): window_count x bins; each row sums to one.")
      .def_property_readonly(
          "histogram_jacobian", [](const HistogramGrid& g) { return RowsX6(g.histogramJacobian()); },
          "dp_k(i)/dr: row k * bins + i, six columns.")
      .def_property_readonly(
          "weight_sums", [](const HistogramGrid& g) { return Eigen::VectorXd(g.weightSums()); },
          "The sum W_k of each window's weights.");

  m.def(
      "matusita",
      [](const HistogramGrid& current, const HistogramGrid& desired) {
        Eigen::VectorXd rho;
        RowsX6 L;
        {
          py::gil_scoped_release nogil;
          matusita(current, desired, rho, &L);
        }
        return py::make_tuple(rho, L);
      },
      py::arg("current"), py::arg("desired"),
      "(rho, L_rho): the Matusita distance of each window (window_count) and its interaction matrix "
      "(window_count x 6) at the current image (docs/derivation.md [matusita], [l-rho]).");
  m.def(
      "bin_residuals",
      [](const HistogramGrid& current, const HistogramGrid& desired, const HistogramGrid* jacobian_from) {
        Eigen::VectorXd e;
        RowsX6 J;
        {
          py::gil_scoped_release nogil;
          binResiduals(current, desired, e, &J, jacobian_from);
        }
        return py::make_tuple(e, J);
      },
      py::arg("current"), py::arg("desired"), py::arg("jacobian_from") = nullptr,
      "(e, J): the bin residuals sqrt(p + eps) - sqrt(p* + eps) (window_count * bins) and their Jacobian "
      "(window_count * bins x 6), taken from jacobian_from (default: the current grid; the desired grid gives its "
      "value at the goal) (docs/derivation.md [bin-residuals], [bin-jacobian]).");
}

// Photometric with the size it was built for, to check frames against.
struct PyPhotometric {
  Photometric feature;
  int width, height;
};

void bindPhotometric(py::module_& m) {
  py::class_<PyPhotometric>(m, "Photometric",
                            "The photometric feature e = I - I* inside the border, with the luminance interaction "
                            "L_I (docs/derivation.md [photometric-error], [luminance-interaction]).")
      .def(py::init([](const PhotometricOptions& o, const CameraParameters& c, int w, int h) {
             return PyPhotometric{Photometric(o, c, w, h), w, h};
           }),
           py::arg("options") = PhotometricOptions{}, py::arg("camera") = CameraParameters{},
           py::arg("width") = 320, py::arg("height") = 240,
           "The feature at an image size; raises ValueError on bad options.")
      .def(
          "set_desired",
          [](PyPhotometric& p, py::handle image) {
            const GreyView im = greyView(image, "image", p.width, p.height);
            py::gil_scoped_release nogil;
            p.feature.setDesired(im);
          },
          py::arg("image"), "Keeps a copy of the desired uint8 image: the array may change afterwards.")
      .def_property_readonly(
          "has_desired", [](const PyPhotometric& p) { return p.feature.hasDesired(); }, "Whether set_desired has run.")
      .def(
          "normal_equations",
          [](const PyPhotometric& p, py::handle image, double z, py::handle depth) {
            const Frame f = frameOf(image, depth, z, p.width, p.height);
            py::gil_scoped_release nogil;
            return f.depth_map.empty() ? p.feature.normalEquations(f.image, z)
                                       : p.feature.normalEquations(f.image, f.depth_map);
          },
          py::arg("image"), py::arg("z") = 1.0, py::arg("depth") = py::none(),
          "H = L^T L and g = L^T e in one pass, never forming L, at constant depth z or with a float32 depth map "
          "(metres), prepared first as the exact depth mode prepares it for this feature.")
      .def(
          "interaction",
          [](const PyPhotometric& p, py::handle image, double z, py::handle depth) {
            const Frame f = frameOf(image, depth, z, p.width, p.height);
            RowsX6 L;
            Eigen::VectorXd e;
            {
              py::gil_scoped_release nogil;
              if (f.depth_map.empty())
                p.feature.interaction(f.image, z, L, e);
              else
                p.feature.interaction(f.image, f.depth_map, L, e);
            }
            return py::make_tuple(L, e);
          },
          py::arg("image"), py::arg("z") = 1.0, py::arg("depth") = py::none(),
          "(L, e): the interaction matrix (N x 6) and the error (N), materialised in raster order inside the "
          "border; a depth map is prepared first, as in normal_equations.")
      .def_property_readonly(
          "options", [](const PyPhotometric& p) { return p.feature.options(); }, "The options (a copy).")
      .def_readonly("width", &PyPhotometric::width, "Image width, pixels.")
      .def_readonly("height", &PyPhotometric::height, "Image height, pixels.");
}

}  // namespace

void bindFeatures(py::module_& m) {
  bindOptions(m);
  bindNormalEquations(m);
  bindHistogramGrid(m);
  bindPhotometric(m);
}

}  // namespace histvs::python

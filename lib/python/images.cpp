// NumPy arrays in and out of the library. Images go in as views of the
// array's own memory: the library reads each row's pixels from adjacent
// addresses, so the column stride must be the element size, while rows may
// be any whole number of elements apart (a crop of a larger image, a
// cv::Mat with padding). Anything else is a ValueError saying what was
// wrong and what is expected, never a silent copy or conversion.
#include <cstdint>
#include <sstream>

#include "bindings.hpp"

namespace histvs::python {

namespace {

std::string shapeText(const py::array& a) {
  std::ostringstream os;
  os << '(';
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

// "1 byte", "4 bytes".
std::string bytes(py::ssize_t n) { return std::to_string(n) + (n == 1 || n == -1 ? " byte" : " bytes"); }

template <class T>
ImageView<T> view(py::handle obj, const char* what, const char* dtype, int width, int height) {
  if (!py::array_t<T>::check_(obj)) {
    if (py::isinstance<py::array>(obj))
      detail::fail(what, " must be a NumPy array of ", dtype, ", got dtype ",
                   py::str(obj.attr("dtype")).cast<std::string>(), "; convert it with .astype(np.", dtype, ").");
    detail::fail(what, " must be a NumPy array of ", dtype, ", got ", Py_TYPE(obj.ptr())->tp_name, ".");
  }
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (a.ndim() != 2)
    detail::fail(what, " must be a 2-dimensional array (height, width), got ", a.ndim(), " dimensions of shape ",
                 shapeText(a), a.ndim() == 3 ? "; convert a colour image to grey first." : ".");
  const py::ssize_t h = a.shape(0), w = a.shape(1);
  if (width >= 0 && (w != width || h != height))
    detail::fail(what, " has shape ", shapeText(a), ", expected (", height, ", ", width,
                 "): the size the object was built for.");
  if (w < 1 || h < 1) detail::fail(what, " is empty (shape ", shapeText(a), ").");
  constexpr auto item = static_cast<py::ssize_t>(sizeof(T));
  // A dimension of size 1 has no meaningful stride (NumPy may store any).
  if (w > 1 && a.strides(1) != item)
    detail::fail(what, "'s pixels in a row must be adjacent (column stride ", bytes(item), "), got a column stride of ",
                 bytes(a.strides(1)), "; pass np.ascontiguousarray(", what, ").");
  const py::ssize_t row = h > 1 ? a.strides(0) : w * item;
  if (row % item != 0 || row < w * item)
    detail::fail(what, "'s row stride must be a whole number of ", item, "-byte elements and at least one row (",
                 bytes(w * item), "), got ", bytes(row), "; pass np.ascontiguousarray(", what, ").");
  if (reinterpret_cast<std::uintptr_t>(a.data()) % alignof(T) != 0)
    detail::fail(what, "'s data must be aligned to ", bytes(alignof(T)), "; pass np.ascontiguousarray(", what, ").");
  return ImageView<T>(static_cast<const T*>(a.data()), static_cast<int>(w), static_cast<int>(h), row / item);
}

}  // namespace

GreyView greyView(py::handle array, const char* what, int width, int height) {
  return view<std::uint8_t>(array, what, "uint8", width, height);
}

DepthView depthView(py::handle array, const char* what, int width, int height) {
  return view<float>(array, what, "float32", width, height);
}

ImageView<double> intensityView(py::handle array, const char* what, int width, int height) {
  return view<double>(array, what, "float64", width, height);
}

Frame frameOf(py::handle image, py::handle depth, double z, int width, int height, py::handle colour) {
  Frame f;
  f.image = greyView(image, "image", width, height);
  if (!depth.is_none()) f.depth_map = depthView(depth, "depth", width, height);
  f.constant_z = z;
  if (!colour.is_none()) {
    const py::sequence planes = py::reinterpret_borrow<py::sequence>(colour);
    if (!py::isinstance<py::sequence>(colour) || py::len(planes) != 3)
      detail::fail("colour must be three uint8 arrays (R, G, B) of the image's shape, got ",
                   py::str(py::type::of(colour)).cast<std::string>(), ".");
    const char* names[] = {"colour[0] (R)", "colour[1] (G)", "colour[2] (B)"};
    for (std::size_t c = 0; c < 3; ++c) f.colour[c] = greyView(planes[c], names[c], width, height);
  }
  return f;
}

py::object toPython(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

nlohmann::json fromPython(const py::object& o) {
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(o, py::arg("allow_nan") = false).cast<std::string>();
  } catch (const py::error_already_set& e) {
    detail::fail("Expected a dict of JSON values (str, int, float, bool, None, list, dict): ", e.what());
  }
  return nlohmann::json::parse(text);
}

Method methodOf(py::handle method) {
  if (py::isinstance<py::str>(method)) return histvs::method(method.cast<std::string>());
  if (py::isinstance<Method>(method)) return method.cast<Method>();
  detail::fail("method must be a method name (histvs.method_names()) or a histvs.Method, got ",
               Py_TYPE(method.ptr())->tp_name, ".");
}

}  // namespace histvs::python

namespace pybind11::detail {

bool type_caster<histvs::Pose>::load(handle src, bool) {
  if (!isinstance<array>(src) && !isinstance<sequence>(src)) return false;
  const auto a = array_t<double, array::c_style | array::forcecast>::ensure(src);
  if (!a) return false;
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    histvs::detail::fail("A pose must be a 4 x 4 homogeneous matrix, got an array of shape ",
                         histvs::python::shapeText(a), ".");
  const double* d = a.data();
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = d[r * 4 + c];
  if (!M.allFinite()) histvs::detail::fail("A pose must be finite, got a matrix with NaN or infinity.");
  if (M(3, 0) != 0 || M(3, 1) != 0 || M(3, 2) != 0 || M(3, 3) != 1)
    histvs::detail::fail("A pose's last row must be (0, 0, 0, 1), got (", M(3, 0), ", ", M(3, 1), ", ", M(3, 2), ", ",
                         M(3, 3), ").");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off < 1e-6) || R.determinant() < 0)
    histvs::detail::fail("A pose's rotation must be orthonormal with determinant 1, got R^T R off the identity by ", off,
                         ".");
  value.matrix() = M;
  return true;
}

handle type_caster<histvs::Pose>::cast(const histvs::Pose& p, return_value_policy, handle) {
  array_t<double> a({4, 4});
  double* d = a.mutable_data();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) d[r * 4 + c] = p.matrix()(r, c);
  return a.release();
}

}  // namespace pybind11::detail

// Method files (docs/usage.md): a method as JSON or YAML on disk. YAML is
// the simulator's (yaml-cpp); the library's part reads and writes a method's
// JSON (Method.to_json, Method.from_json).
#include "histvs_sim/files/method_files.hpp"
#include "sim_bindings.hpp"

namespace histvs::python {

void bindMethodFiles(py::module_& m) {
  m.def("load_method_file", &sim::readMethodFile, py::arg("path"),
        "The Method a JSON or YAML (.yaml, .yml) file describes (Method.to_json() saved with json.dump, "
        "save_method_file's file, or a run's summary.json); raises ValueError naming the file and the first bad key.");
  m.def("save_method_file", [](const Method& x, const std::string& path) { sim::writeMethodFile(path, x); },
        py::arg("method"), py::arg("path"),
        "Writes the method's to_json() to the file, as YAML for .yaml and .yml and JSON otherwise, atomically.");
}

}  // namespace histvs::python

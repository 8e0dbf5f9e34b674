#pragma once
// What the simulator's part of the histvs Python module shares (bound by
// bindSimulator after the library's part): OpenCV images as NumPy arrays,
// the Python face of the renderers, and one bind function per area.
#include <opencv2/core/mat.hpp>

#include "bindings.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/render/scene_renderer.hpp"
#include "histvs_sim/scenarios/scenario.hpp"

namespace histvs::python {

// New arrays holding a copy of an image (CV_8UC1, CV_32FC1 or CV_32SC1).
py::array matToArray(const cv::Mat& m);
// A NumPy array of the size and a cv::Mat header on its memory, for the
// renderers to draw into without a copy.
struct ArrayMat {
  py::array array;
  cv::Mat mat;
};
ArrayMat newImage(int width, int height, int cv_type);

// A renderer at a camera and image size. `make` builds a SceneRenderer of
// the same scene for a SimulatedPlant, which owns its renderer; the ray
// caster's scene is shared between them, never copied.
struct PyRenderer {
  std::function<std::unique_ptr<sim::SceneRenderer>()> make;
  std::unique_ptr<sim::SceneRenderer> renderer;
  std::shared_ptr<const sim::RaycastScene> raycast;  // set for the ray caster
  sim::RaycastOptions raycast_options;
  CameraParameters camera;
  int width = 320, height = 240;
  std::string label;
  long uncovered = 0;
};

// A PyRenderer of a scenario's scene (sim::makeRenderer).
std::shared_ptr<PyRenderer> rendererOf(const sim::Scene& scene);

// --- one bind function per area, in the order bindSimulator calls them -----
void bindRobotSetup(py::module_& m);   // the simulated robot, calibration errors, both together
void bindMethodFiles(py::module_& m);  // load_method_file, save_method_file (JSON and YAML)
void bindRenderers(py::module_& m);    // planar renderer, ray caster, scene files, textures
void bindScenarios(py::module_& m);    // scenes, scenarios, perturbations, SimulatedPlant
void bindStudies(py::module_& m);      // compare and depth studies
void bindTiming(py::module_& m);       // the native loop the benchmark compares against
void bindRecordings(py::module_& m);   // RecordedSequence and LoadedFrame, and the replay's reader for them

}  // namespace histvs::python

// The simulator's renderers: the exact planar renderer and the Embree ray
// caster, each at a camera and image size, drawing straight into new NumPy
// arrays (the renderers reuse a buffer of the right size, and the buffer
// they are given is the array's memory). Scenes for the ray caster come
// from YAML files (docs/scene-format.md) or from the study presets.
#include "sim_bindings.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/raycast/scene_presets.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/texture.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

namespace histvs::python {

namespace {

struct PyPlanarRenderer : PyRenderer {};
struct PyRaycastRenderer : PyRenderer {};

using SceneHolder = std::shared_ptr<sim::RaycastScene>;

// The image and depth at a pose, and the object ids for the ray caster.
py::tuple render(PyRenderer& r, const Pose& cMo, bool ids) {
  const ArrayMat image = newImage(r.width, r.height, CV_8UC1), depth = newImage(r.width, r.height, CV_32FC1);
  if (r.raycast) {
    const ArrayMat id = newImage(r.width, r.height, CV_32SC1);
    sim::RaycastRendering out;
    out.image = image.mat;
    out.depth = depth.mat;
    out.object_id = id.mat;
    {
      py::gil_scoped_release nogil;
      sim::renderRaycast(*r.raycast, cMo, r.camera, r.width, r.height, r.raycast_options, out);
    }
    r.uncovered = out.uncovered;
    return ids ? py::make_tuple(image.array, depth.array, id.array) : py::make_tuple(image.array, depth.array);
  }
  sim::Rendering out{image.mat, depth.mat, 0};
  {
    py::gil_scoped_release nogil;
    r.renderer->render(cMo, r.camera, r.width, r.height, out);
  }
  r.uncovered = out.uncovered;
  return py::make_tuple(image.array, depth.array);
}

// (rgb, depth): the R, G, B planes as one (height, width, 3) uint8 array.
py::tuple renderColour(PyRenderer& r, const Pose& cMo) {
  sim::Rendering out;
  {
    py::gil_scoped_release nogil;
    r.renderer->render(cMo, r.camera, r.width, r.height, out);
  }
  r.uncovered = out.uncovered;
  if (out.colour[0].empty())
    detail::fail("This renderer's scene is grey: make it with colour=True (or a Scene with colour set).");
  py::array_t<std::uint8_t> rgb({static_cast<py::ssize_t>(r.height), static_cast<py::ssize_t>(r.width),
                                 static_cast<py::ssize_t>(3)});
  auto a = rgb.mutable_unchecked<3>();
  for (int v = 0; v < r.height; ++v)
    for (int u = 0; u < r.width; ++u)
      for (int c = 0; c < 3; ++c) a(v, u, c) = out.colour[static_cast<std::size_t>(c)].at<std::uint8_t>(v, u);
  return py::make_tuple(rgb, matToArray(out.depth));
}

void setSize(PyRenderer& r, const CameraParameters& camera, int width, int height) {
  camera.validate();
  if (width < 1 || height < 1) detail::fail("Image size must be positive, got ", width, " x ", height, ".");
  r.camera = camera;
  r.width = width;
  r.height = height;
}

cv::Mat textureOf(py::handle texture) {
  if (texture.is_none()) return sim::defaultTexture();
  if (py::isinstance<py::str>(texture)) return sim::loadTexture(texture.cast<std::string>());
  const GreyView v = greyView(texture, "texture");
  // The scene keeps its own texture: the array may change afterwards.
  return cv::Mat(v.height, v.width, CV_8UC1, const_cast<std::uint8_t*>(v.data), v.stride).clone();
}

SceneHolder sceneOf(py::handle scene, int threads) {
  if (py::isinstance<sim::RaycastScene>(scene)) return scene.cast<SceneHolder>();
  const sim::SceneDescription d = py::isinstance<py::str>(scene) ? sim::loadSceneFile(scene.cast<std::string>())
                                                                 : scene.cast<sim::SceneDescription>();
  py::gil_scoped_release nogil;
  return std::make_shared<sim::RaycastScene>(d, threads);
}

void bindScenes(py::module_& m) {
  py::class_<sim::Surface>(m, "Surface", "One surface of a ray-cast scene (read-only here; docs/scene-format.md).")
      .def_property_readonly(
          "kind", [](const sim::Surface& s) { return std::string(sim::toString(s.kind)); },
          "'plane', 'box', 'sphere', 'heightfield' or 'mesh'.")
      .def_readonly("name", &sim::Surface::name, "Its name in the scene file.")
      .def_readonly("id", &sim::Surface::id, "The id written to the object-id mask.")
      .def_readonly("world_from_surface", &sim::Surface::world_from_surface, "Its pose in the world, 4 x 4.")
      .def_readonly("width_m", &sim::Surface::width_m, "Plane, box, heightfield width, m.")
      .def_readonly("height_m", &sim::Surface::height_m, "Plane, box, heightfield height, m.")
      .def_readonly("depth_m", &sim::Surface::depth_m, "Box depth, m.")
      .def_readonly("radius_m", &sim::Surface::radius_m, "Sphere radius, m.")
      .def_readonly("amplitude_m", &sim::Surface::amplitude_m, "Heightfield amplitude, m.")
      .def_readonly("frequency_per_m", &sim::Surface::frequency_per_m, "Heightfield frequency, cycles per metre.")
      .def_readonly("mesh_path", &sim::Surface::mesh_path, "Mesh OBJ file.");

  py::class_<sim::SceneDescription>(m, "SceneDescription",
                                    "A ray-cast scene as data: surfaces and an optional light (load_scene, "
                                    "parse_scene, relief, plane_with_object).")
      .def_readonly("surfaces", &sim::SceneDescription::surfaces, "The Surface list.")
      .def_property_readonly(
          "has_light", [](const sim::SceneDescription& d) { return d.light.has_value(); },
          "Whether a directional light shades it.")
      .def("validate", &sim::SceneDescription::validate, "Raises ValueError naming the surface and field.");

  py::class_<sim::RaycastScene, SceneHolder>(m, "RaycastScene",
                                             "The Embree scene of a SceneDescription, built once and shared by any "
                                             "number of renderers and threads.")
      .def(py::init([](const sim::SceneDescription& d, int threads) {
             py::gil_scoped_release nogil;
             return std::make_shared<sim::RaycastScene>(d, threads);
           }),
           py::arg("description"), py::arg("threads") = 0,
           "Reads the textures and meshes and builds the acceleration structure on at most `threads` threads (0: "
           "all cores). Raises ValueError on bad input, RuntimeError when Embree fails.")
      .def_property_readonly("triangle_count", &sim::RaycastScene::triangleCount, "Triangles after tessellation.")
      .def_property_readonly("description", &sim::RaycastScene::description, "Its SceneDescription (a copy).");

  m.def("load_scene", &sim::loadSceneFile, py::arg("path"),
        "A SceneDescription from a YAML file (docs/scene-format.md); relative texture and mesh paths resolve "
        "against the file's folder. Raises ValueError naming file:line:column, the key and the bad value.");
  m.def("parse_scene", &sim::parseScene, py::arg("text"), py::arg("source") = "<string>", py::arg("base_dir") = ".",
        "A SceneDescription from YAML text; source names it in messages, base_dir resolves relative paths.");
  m.def(
      "relief",
      [](double amplitude_m, double frequency_per_m) { return sim::relief(amplitude_m, frequency_per_m); },
      py::arg("amplitude_m"), py::arg("frequency_per_m"),
      "The depth study's sinusoidal relief z = a sin(2 pi f x) sin(2 pi f y) over a 1.44 x 1.032 m plane.");
  m.def(
      "plane_with_object",
      [](const std::string& shape, double size_m, double x_m, double y_m) {
        sim::PlaneWithObjectOptions o;
        if (shape == "box")
          o.shape = sim::ObjectShape::box;
        else if (shape == "sphere")
          o.shape = sim::ObjectShape::sphere;
        else
          detail::fail("shape must be 'box' or 'sphere', got '", shape, "'.");
        o.object_size_m = size_m;
        o.object_position_m = {x_m, y_m};
        return sim::planeWithObject(o);
      },
      py::arg("shape") = "box", py::arg("size_m") = 0.25, py::arg("x_m") = 0.0, py::arg("y_m") = 0.0,
      "A textured 1.44 x 1.032 m plane with a box or sphere of that size standing on it at (x, y) (surface 0 the "
      "plane, 1 the object).");

  m.def("default_texture_path", &sim::defaultTexturePath, "Klimt.pgm's path when visp-images-data is installed, else ''.");
  m.def(
      "default_texture", [] { return matToArray(sim::defaultTexture()); },
      "The default texture (Klimt, else the procedural one) as a uint8 array.");
  m.def(
      "procedural_texture", [](int width, int height, unsigned seed) { return matToArray(sim::proceduralTexture(width, height, seed)); },
      py::arg("width") = 640, py::arg("height") = 480, py::arg("seed") = 1,
      "A deterministic band-limited texture, uint8.");
  m.def(
      "load_texture", [](const std::string& path) { return matToArray(sim::loadTexture(path)); }, py::arg("path"),
      "An image file as 8-bit grey; raises ValueError naming the path when it cannot be read.");
}

void bindRendererClasses(py::module_& m) {
  py::class_<PyRenderer, std::shared_ptr<PyRenderer>>(m, "Renderer",
                                                      "A scene seen by a camera at an image size: render(pose) gives "
                                                      "the image and its exact depth.")
      .def(
          "render", [](PyRenderer& r, const Pose& cMo) { return render(r, cMo, false); }, py::arg("pose"),
          "(image, depth) seen from pose cMo (the scene's frame in the camera frame, 4 x 4): new arrays, uint8 and "
          "float32 (camera-frame Z in metres, 0 where nothing is seen), of shape (height, width).")
      .def("render_colour", &renderColour, py::arg("pose"),
           "(rgb, depth) of a colour scene: the R, G, B planes as a (height, width, 3) uint8 array, whose luma is "
           "render()'s image, and the depth; raises ValueError on a grey scene.")
      .def("describe", [](const PyRenderer& r) { return r.renderer->describe(); }, "One line: the renderer and its scene.")
      .def_readonly("camera", &PyRenderer::camera, "The Camera.")
      .def_readonly("width", &PyRenderer::width, "Image width, pixels.")
      .def_readonly("height", &PyRenderer::height, "Image height, pixels.")
      .def_readonly("label", &PyRenderer::label, "The texture path, 'procedural', or the ray-cast scene's name.")
      .def_readonly("uncovered", &PyRenderer::uncovered, "Pixels that saw no surface in the last render.");

  py::class_<PyPlanarRenderer, PyRenderer, std::shared_ptr<PyPlanarRenderer>>(
      m, "PlanarRenderer", "A textured rectangle z = 0, exact ray-plane intersection with bilinear sampling.")
      .def(py::init([](py::handle texture, double plane_width_m, double plane_height_m, const CameraParameters& camera,
                       int width, int height, int supersampling, int background, bool colour) {
             auto r = std::make_shared<PyPlanarRenderer>();
             setSize(*r, camera, width, height);
             sim::PlanarScene scene;
             if (colour) {
               if (!texture.is_none() && !py::isinstance<py::str>(texture))
                 detail::fail("A colour planar renderer takes its texture as a file path or None (the colour Klimt).");
               scene.colour = texture.is_none() ? sim::defaultColourTexture()
                                                : sim::loadColourTexture(texture.cast<std::string>());
               sim::lumaOf(scene.colour, scene.texture);
             } else {
               scene.texture = textureOf(texture);
             }
             scene.width_m = plane_width_m;
             scene.height_m = plane_height_m;
             const sim::RenderOptions options{supersampling, background};
             r->make = [scene, options] { return std::make_unique<sim::PlanarRenderer>(scene, options); };
             r->renderer = r->make();
             r->label = texture.is_none() ? (sim::defaultTexturePath().empty() ? "procedural" : sim::defaultTexturePath())
                        : py::isinstance<py::str>(texture) ? texture.cast<std::string>()
                                                           : "array";
             return r;
           }),
           py::arg("texture") = py::none(), py::arg("plane_width_m") = 0.36, py::arg("plane_height_m") = 0.258,
           py::arg("camera") = CameraParameters{}, py::arg("width") = 320, py::arg("height") = 240,
           py::arg("supersampling") = 1, py::arg("background") = 0, py::arg("colour") = false,
           "The plane with a texture (None: the default texture; a path; or a uint8 array, copied) stretched over "
           "plane_width_m x plane_height_m, seen at width x height with k x k supersampling; pixels that see "
           "nothing take the grey level background. colour=True: the texture (a path, or None: the colour Klimt) "
           "in colour, for render_colour.");

  py::class_<PyRaycastRenderer, PyRenderer, std::shared_ptr<PyRaycastRenderer>>(
      m, "RaycastRenderer", "Primary-ray rendering of a ray-cast scene with exact depth and object ids.")
      .def(py::init([](py::handle scene, const CameraParameters& camera, int width, int height, int supersampling,
                       int background, int threads, bool colour) {
             auto r = std::make_shared<PyRaycastRenderer>();
             setSize(*r, camera, width, height);
             r->raycast_options = {supersampling, background, threads, colour};
             r->raycast_options.validate();
             r->raycast = sceneOf(scene, threads);
             r->make = [s = r->raycast, o = r->raycast_options] { return std::make_unique<sim::RaycastRenderer>(s, o); };
             r->renderer = r->make();
             r->label = py::isinstance<py::str>(scene) ? scene.cast<std::string>() : "raycast scene";
             return r;
           }),
           py::arg("scene"), py::arg("camera") = CameraParameters{}, py::arg("width") = 320, py::arg("height") = 240,
           py::arg("supersampling") = 1, py::arg("background") = 0, py::arg("threads") = 0, py::arg("colour") = false,
           "A scene (a YAML file's path, a SceneDescription or a RaycastScene) seen at width x height (colour=True: in colour, for render_colour); threads "
           "render tiles (0: all cores; the result does not depend on it).")
      .def(
          "render_with_ids", [](PyRenderer& r, const Pose& cMo) { return render(r, cMo, true); }, py::arg("pose"),
          "(image, depth, object_id): render() and the int32 id of the surface hit at each pixel centre (-1: none).");
}

}  // namespace

std::shared_ptr<PyRenderer> rendererOf(const sim::Scene& scene) {
  scene.validate();
  auto r = std::make_shared<PyRenderer>();
  r->camera = scene.camera;
  r->width = scene.width;
  r->height = scene.height;
  r->make = [scene] {
    std::string label;
    return sim::makeRenderer(scene, label);
  };
  r->renderer = sim::makeRenderer(scene, r->label);
  r->raycast = scene.raycast_scene;
  r->raycast_options = scene.raycast;
  return r;
}

void bindRenderers(py::module_& m) {
  bindScenes(m);
  bindRendererClasses(m);
  m.def("make_renderer", &rendererOf, py::arg("scene"),
        "The Renderer of a scenario's Scene: its plane and texture, or its ray-cast scene, at its camera and size.");
}

}  // namespace histvs::python

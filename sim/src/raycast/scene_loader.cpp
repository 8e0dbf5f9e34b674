// The YAML scene format, version 1 (docs/scene-format.md has the details).
//
//   light:                          # optional; without it, albedo only
//     kind: directional             # directional (default) | point
//     towards: [0.3, -0.5, -1]      # directional: world direction to the light
//     ambient: 0.3                  # 0..1
//     attached: camera              # point: camera | world
//     position: [0, 0, 0]           # point: metres in that frame (required for world)
//     intensity: 1                  # point: E at the reference distance
//     reference_distance: 0.2       # point: metres, optional (docs/lighting.md [falloff])
//   surfaces:
//     - kind: plane                 # plane | box | sphere | heightfield | mesh
//       name: floor                 # optional, for messages
//       id: 0                       # optional, default: index in the list
//       pose: [0, 0, 0, 0, 0, 0]    # world_from_surface: tx ty tz (m), theta-u (rad)
//       size: [1.44, 1.032]         # plane, heightfield: [w, h]; box: [w, h, d]
//       radius: 0.1                 # sphere
//       amplitude: 0.01             # heightfield (m)
//       frequency: 5                # heightfield (cycles per metre)
//       cells_per_wavelength: 32    # heightfield, optional
//       path: part.obj              # mesh
//       scale: 0.001                # mesh, metres per OBJ unit, optional
//       texture:                    # optional, default procedural, seed = index + 1
//         kind: image               # image | procedural
//         path: Klimt.pgm           # image
//         seed: 1                   # procedural, optional
//         width: 640                # procedural, optional
//         height: 480               # procedural, optional
//         mapping: uv               # uv | planar | triplanar, optional
//         scale: 0.36               # planar and triplanar only: metres per image width
//       material: {ks: 0.2, shininess: 40}  # optional, under a point light
//
// Keys that do not apply to a surface's kind are errors, not silently
// ignored, so that a typo never renders a different scene than intended.
#include "histvs_sim/raycast/scene_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string_view>
#include <vector>

#include "histvs/error.hpp"

namespace histvs::sim {
namespace {

namespace fs = std::filesystem;

class Parser {
 public:
  Parser(std::string source, fs::path base_dir) : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  SceneDescription scene(const YAML::Node& root) {
    if (!root.IsMap()) fail(root, "scene", "the scene must be a map with a 'surfaces' list");
    allowKeys(root, "scene", {"surfaces", "light"});
    SceneDescription d;
    const YAML::Node surfaces = root["surfaces"];
    if (!surfaces) fail(root, "scene", "the key 'surfaces' is missing");
    if (!surfaces.IsSequence()) fail(surfaces, "surfaces", "expected a list of surfaces");
    for (std::size_t i = 0; i < surfaces.size(); ++i)
      d.surfaces.push_back(surface(surfaces[i], "surfaces[" + std::to_string(i) + "]", static_cast<int>(i)));
    if (const YAML::Node l = root["light"]) light(l, d);
    return d;
  }

 private:
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    std::ostringstream os;
    os << source_;
    const YAML::Mark m = node.Mark();
    if (m.line >= 0) os << ':' << m.line + 1 << ':' << m.column + 1;
    os << ": " << key << ": " << what << '.';
    throw InvalidArgument(os.str());
  }

  static std::string quoted(const YAML::Node& node) {
    std::ostringstream os;
    os << '\'';
    if (node.IsScalar()) {
      os << node.Scalar();
    } else {
      os << node;
    }
    os << '\'';
    return os.str();
  }

  void allowKeys(const YAML::Node& map, const std::string& key, const std::vector<std::string_view>& allowed) {
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      bool ok = false;
      for (std::string_view a : allowed) ok = ok || a == k;
      if (ok) continue;
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, key, "unknown key '" + k + "' (allowed here: " + list + ")");
    }
  }

  double number(const YAML::Node& node, const std::string& key) {
    double x = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, x) || !std::isfinite(x))
      fail(node, key, "expected a finite number, got " + quoted(node));
    return x;
  }

  double positive(const YAML::Node& node, const std::string& key) {
    const double x = number(node, key);
    if (!(x > 0)) fail(node, key, "must be positive, got " + node.Scalar());
    return x;
  }

  long integer(const YAML::Node& node, const std::string& key, long lo, long hi) {
    long x = 0;
    if (!node.IsScalar() || !YAML::convert<long>::decode(node, x))
      fail(node, key, "expected an integer, got " + quoted(node));
    if (x < lo || x > hi)
      fail(node, key, "must be within " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + node.Scalar());
    return x;
  }

  std::string text(const YAML::Node& node, const std::string& key) {
    if (!node.IsScalar()) fail(node, key, "expected a string, got " + quoted(node));
    return node.Scalar();
  }

  YAML::Node required(const YAML::Node& map, const char* name, const std::string& key, const char* why) {
    const YAML::Node n = map[name];
    if (!n) fail(map, key, std::string("the key '") + name + "' is missing (" + why + ")");
    return n;
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& key, std::size_t count, bool must_be_positive) {
    if (!node.IsSequence() || node.size() != count)
      fail(node, key, "expected a list of " + std::to_string(count) + " numbers, got " + quoted(node));
    std::vector<double> v;
    for (std::size_t i = 0; i < count; ++i) {
      const std::string k = key + "[" + std::to_string(i) + "]";
      v.push_back(must_be_positive ? positive(node[i], k) : number(node[i], k));
    }
    return v;
  }

  std::string existingFile(const YAML::Node& node, const std::string& key) {
    const std::string given = text(node, key);
    fs::path p(given);
    if (p.is_relative()) p = base_dir_ / p;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      fail(node, key,
           "the file '" + given + "' (" + p.string() + ") " +
               (fs::is_directory(p, ec) ? "is a folder, not a file"
                                        : fs::exists(p, ec) ? "is not a regular file" : "does not exist"));
    return p.string();
  }

  Surface surface(const YAML::Node& node, const std::string& key, int index) {
    if (!node.IsMap()) fail(node, key, "expected a map describing a surface, got " + quoted(node));
    Surface s;
    s.id = index;
    const YAML::Node kind = required(node, "kind", key, "plane, box, sphere, heightfield or mesh");
    const std::string k = text(kind, key + ".kind");
    std::vector<std::string_view> keys;
    if (k == "plane") {
      s.kind = SurfaceKind::plane;
      keys = {"kind", "name", "id", "pose", "texture", "material", "size"};
    } else if (k == "box") {
      s.kind = SurfaceKind::box;
      keys = {"kind", "name", "id", "pose", "texture", "material", "size"};
    } else if (k == "sphere") {
      s.kind = SurfaceKind::sphere;
      keys = {"kind", "name", "id", "pose", "texture", "material", "radius"};
    } else if (k == "heightfield") {
      s.kind = SurfaceKind::heightfield;
      keys = {"kind", "name", "id", "pose", "texture", "material", "size", "amplitude", "frequency", "cells_per_wavelength"};
    } else if (k == "mesh") {
      s.kind = SurfaceKind::mesh;
      keys = {"kind", "name", "id", "pose", "texture", "material", "path", "scale"};
    } else {
      fail(kind, key + ".kind", "unknown surface kind '" + k + "' (expected plane, box, sphere, heightfield or mesh)");
    }
    allowKeys(node, key, keys);

    if (const YAML::Node n = node["name"]) s.name = text(n, key + ".name");
    if (const YAML::Node n = node["id"]) s.id = static_cast<int>(integer(n, key + ".id", 0, 1 << 30));
    if (const YAML::Node n = node["pose"]) {
      const std::vector<double> p = numbers(n, key + ".pose", 6, false);
      Vector6d r;
      for (int i = 0; i < 6; ++i) r[i] = p[i];
      s.world_from_surface = poseFromVector(r);
    }
    switch (s.kind) {
      case SurfaceKind::plane:
      case SurfaceKind::heightfield: {
        const std::vector<double> size = numbers(required(node, "size", key, "[width, height] in metres"), key + ".size", 2, true);
        s.width_m = size[0];
        s.height_m = size[1];
        break;
      }
      case SurfaceKind::box: {
        const std::vector<double> size =
            numbers(required(node, "size", key, "[width, height, depth] in metres"), key + ".size", 3, true);
        s.width_m = size[0];
        s.height_m = size[1];
        s.depth_m = size[2];
        break;
      }
      case SurfaceKind::sphere:
        s.radius_m = positive(required(node, "radius", key, "in metres"), key + ".radius");
        break;
      case SurfaceKind::mesh:
        s.mesh_path = existingFile(required(node, "path", key, "the OBJ file"), key + ".path");
        if (const YAML::Node n = node["scale"]) s.mesh_scale = positive(n, key + ".scale");
        break;
    }
    if (s.kind == SurfaceKind::heightfield) {
      s.amplitude_m = number(required(node, "amplitude", key, "in metres"), key + ".amplitude");
      const YAML::Node f = required(node, "frequency", key, "in cycles per metre");
      s.frequency_per_m = number(f, key + ".frequency");
      if (s.frequency_per_m < 0) fail(f, key + ".frequency", "must be >= 0, got " + f.Scalar());
      if (const YAML::Node n = node["cells_per_wavelength"])
        s.cells_per_wavelength = static_cast<int>(integer(n, key + ".cells_per_wavelength", 2, 1024));
    }
    s.texture.seed = static_cast<unsigned>(index + 1);
    if (const YAML::Node t = node["texture"]) s.texture = texture(t, key + ".texture", s.texture.seed);
    if (const YAML::Node m = node["material"]) s.material = material(m, key + ".material");

    // The checks above name the YAML key; this catches what only the whole
    // surface can tell (a heightfield too fine to tessellate).
    try {
      s.validate();
    } catch (const InvalidArgument& e) {
      fail(node, key, e.what());
    }
    return s;
  }

  TextureSpec texture(const YAML::Node& node, const std::string& key, unsigned default_seed) {
    if (!node.IsMap()) fail(node, key, "expected a map describing a texture, got " + quoted(node));
    TextureSpec t;
    t.seed = default_seed;
    const YAML::Node kind = required(node, "kind", key, "image or procedural");
    const std::string k = text(kind, key + ".kind");
    if (k == "image") {
      t.kind = TextureKind::image;
      allowKeys(node, key, {"kind", "path", "mapping", "scale"});
      const YAML::Node path = required(node, "path", key, "the image file");
      t.path = existingFile(path, key + ".path");
      if (!cv::haveImageReader(t.path)) fail(path, key + ".path", "'" + path.Scalar() + "' is not an image OpenCV can read");
    } else if (k == "procedural") {
      t.kind = TextureKind::procedural;
      allowKeys(node, key, {"kind", "seed", "width", "height", "mapping", "scale"});
      if (const YAML::Node n = node["seed"]) t.seed = static_cast<unsigned>(integer(n, key + ".seed", 0, 0xffffffffL));
      if (const YAML::Node n = node["width"]) t.width = static_cast<int>(integer(n, key + ".width", 2, 8192));
      if (const YAML::Node n = node["height"]) t.height = static_cast<int>(integer(n, key + ".height", 2, 8192));
    } else {
      fail(kind, key + ".kind", "unknown texture kind '" + k + "' (expected image or procedural)");
    }
    if (const YAML::Node m = node["mapping"]) {
      const std::string v = text(m, key + ".mapping");
      if (v == "uv") t.mapping = TextureMapping::uv;
      else if (v == "planar") t.mapping = TextureMapping::planar;
      else if (v == "triplanar") t.mapping = TextureMapping::triplanar;
      else fail(m, key + ".mapping", "unknown mapping '" + v + "' (expected uv, planar or triplanar)");
    }
    if (const YAML::Node n = node["scale"]) {
      if (t.mapping == TextureMapping::uv)
        fail(n, key + ".scale", "applies to planar and triplanar mappings only, the mapping here is uv");
      t.scale_m = positive(n, key + ".scale");
    }
    return t;
  }

  Material material(const YAML::Node& node, const std::string& key) {
    if (!node.IsMap()) fail(node, key, "expected a map with 'ks' and 'shininess', got " + quoted(node));
    allowKeys(node, key, {"ks", "shininess"});
    Material m;
    if (const YAML::Node n = node["ks"]) {
      m.ks = number(n, key + ".ks");
      if (m.ks < 0 || m.ks > 1) fail(n, key + ".ks", "must be within 0..1, got " + n.Scalar());
    }
    if (const YAML::Node n = node["shininess"]) m.shininess = positive(n, key + ".shininess");
    try {
      m.validate();
    } catch (const InvalidArgument& e) {
      fail(node, key, e.what());
    }
    return m;
  }

  double ambient(const YAML::Node& node) {
    const double a = number(node, "light.ambient");
    if (a < 0 || a > 1) fail(node, "light.ambient", "must be within 0..1, got " + node.Scalar());
    return a;
  }

  // kind: directional (the default, the format's first light) or point.
  void light(const YAML::Node& node, SceneDescription& d) {
    if (!node.IsMap()) fail(node, "light", "expected a map describing the light, got " + quoted(node));
    std::string k = "directional";
    if (const YAML::Node kind = node["kind"]) {
      k = text(kind, "light.kind");
      if (k != "directional" && k != "point")
        fail(kind, "light.kind", "unknown light kind '" + k + "' (expected directional or point)");
    }
    if (k == "directional") {
      allowKeys(node, "light", {"kind", "towards", "ambient"});
      DirectionalLight l;
      const YAML::Node towards = required(node, "towards", "light", "the world direction to the light");
      const std::vector<double> v = numbers(towards, "light.towards", 3, false);
      l.towards_light = Eigen::Vector3d(v[0], v[1], v[2]);
      if (l.towards_light.norm() == 0) fail(towards, "light.towards", "must not be the zero vector");
      if (const YAML::Node a = node["ambient"]) l.ambient = ambient(a);
      d.light = l;
      return;
    }
    allowKeys(node, "light", {"kind", "attached", "position", "intensity", "ambient", "reference_distance"});
    PointLight l;
    if (const YAML::Node a = node["attached"]) {
      const std::string v = text(a, "light.attached");
      if (v == "camera") l.attached = LightAttachment::camera;
      else if (v == "world") l.attached = LightAttachment::world;
      else fail(a, "light.attached", "unknown attachment '" + v + "' (expected camera or world)");
    }
    if (const YAML::Node p = node["position"]) {
      const std::vector<double> v = numbers(p, "light.position", 3, false);
      l.position = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (l.attached == LightAttachment::world) {
      fail(node, "light", "the key 'position' is missing (a world light's position in metres)");
    }
    if (const YAML::Node n = node["intensity"]) {
      l.intensity = number(n, "light.intensity");
      if (l.intensity < 0 || l.intensity > 1000) fail(n, "light.intensity", "must be within 0..1000, got " + n.Scalar());
    }
    if (const YAML::Node a = node["ambient"]) l.ambient = ambient(a);
    if (const YAML::Node n = node["reference_distance"]) l.reference_distance_m = positive(n, "light.reference_distance");
    d.point_light = l;
  }

  std::string source_;
  fs::path base_dir_;
};

}  // namespace

SceneDescription parseScene(const std::string& text, const std::string& source, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << source;
    if (e.mark.line >= 0) os << ':' << e.mark.line + 1 << ':' << e.mark.column + 1;
    os << ": not valid YAML: " << e.msg << '.';
    throw InvalidArgument(os.str());
  }
  return Parser(source, base_dir).scene(root);
}

SceneDescription loadSceneFile(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) detail::fail("Scene file '", path, "' does not exist or is not a file.");
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::fail("Scene file '", path, "' cannot be opened for reading.");
  std::ostringstream text;
  text << in.rdbuf();
  return parseScene(text.str(), path, fs::path(path).parent_path().string());
}

}  // namespace histvs::sim

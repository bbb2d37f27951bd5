// VIEW: the JSON schema of SPEC.md "VIEW", parsed strictly and written back (limner/view_section.h).
#include "limner/view_section.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <set>

#include "limner/pack_format.h"

namespace limner::views {
namespace {

// Floats stay floats: shortest round-trip digits out, strtof in, so a saved view renders the
// same bits it was saved from.
using Json = nlohmann::basic_json<std::map, std::vector, std::string, bool, std::int64_t, std::uint64_t, float>;

struct SchemaError {
  Errc code;
  std::string message;
};

[[noreturn]] void refuse(const std::string& path, const std::string& what, Errc code = Errc::bad_input) {
  throw SchemaError{code, path + ": " + what};
}

// Every key of `j` must be one of `allowed`.
void only_keys(const Json& j, const std::string& path, std::initializer_list<const char*> allowed) {
  if (!j.is_object()) refuse(path, "must be an object");
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) refuse(path + "." + key, "unknown key");
  }
}

float number(const Json& j, const std::string& path) {
  if (!j.is_number()) refuse(path, "must be a number");
  const float v = j.get<float>();
  if (!std::isfinite(v)) refuse(path, "must be finite");
  return v;
}

float number_in(const Json& j, const std::string& path, float lo, float hi, const char* range) {
  const float v = number(j, path);
  if (!(v >= lo && v <= hi)) refuse(path, std::string("must be ") + range);
  return v;
}

bool boolean(const Json& j, const std::string& path) {
  if (!j.is_boolean()) refuse(path, "must be true or false");
  return j.get<bool>();
}

template <size_t N>
std::array<float, N> numbers(const Json& j, const std::string& path) {
  if (!j.is_array() || j.size() != N) refuse(path, "must be an array of " + std::to_string(N) + " numbers");
  std::array<float, N> out{};
  for (size_t i = 0; i < N; ++i) out[i] = number(j[i], path + "[" + std::to_string(i) + "]");
  return out;
}

Vec3 nonzero3(const Json& j, const std::string& path) {
  const Vec3 v = numbers<3>(j, path);
  if (std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) <= 1e-9f) refuse(path, "must not be the zero vector");
  return v;
}

bool valid_utf8(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    const auto c = uint8_t(s[i]);
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (size_t k = 1; k < n; ++k)
      if ((uint8_t(s[i + k]) & 0xC0) != 0x80) return false;
    i += n;
  }
  return true;
}

std::string name_problem(std::string_view name) {
  if (name.empty()) return "a view name must not be empty";
  if (name.size() > pack::kMaxViewNameBytes)
    return "a view name has at most " + std::to_string(pack::kMaxViewNameBytes) + " bytes, '" + std::string(name) +
           "' has " + std::to_string(name.size());
  if (!valid_utf8(name)) return "a view name must be UTF-8";
  for (char c : name)
    if (uint8_t(c) < 0x20 || c == 0x7F) return "a view name must not contain control characters";
  return {};
}

Plane parse_plane(const Json& j, const std::string& path) {
  only_keys(j, path, {"point", "normal"});
  if (!j.contains("point") || !j.contains("normal")) refuse(path, "needs point and normal");
  return Plane{numbers<3>(j["point"], path + ".point"), nonzero3(j["normal"], path + ".normal")};
}

Camera parse_camera(const Json& j, const std::string& path) {
  only_keys(j, path, {"eye", "target", "up", "fov"});
  if (!j.contains("eye") || !j.contains("target")) refuse(path, "needs eye and target");
  Camera c;
  c.eye = numbers<3>(j["eye"], path + ".eye");
  c.target = numbers<3>(j["target"], path + ".target");
  if (c.eye == c.target) refuse(path, "eye and target coincide");
  if (j.contains("up")) c.up = nonzero3(j["up"], path + ".up");
  if (j.contains("fov")) c.fov = number_in(j["fov"], path + ".fov", 1, 179, "1..179 degrees");
  return c;
}

Orbit parse_orbit(const Json& j, const std::string& path) {
  only_keys(j, path, {"yaw", "pitch", "distance"});
  Orbit o;
  if (j.contains("yaw")) o.yaw = number(j["yaw"], path + ".yaw");
  if (j.contains("pitch")) o.pitch = number_in(j["pitch"], path + ".pitch", -89, 89, "-89..89 degrees");
  if (j.contains("distance")) o.distance = number_in(j["distance"], path + ".distance", 0.01f, 100, "0.01..100");
  return o;
}

SliceView parse_slice(const Json& j, const std::string& path) {
  only_keys(j, path, {"pan", "zoom", "rotation"});
  SliceView s;
  if (j.contains("pan")) {
    const auto pan = numbers<2>(j["pan"], path + ".pan");
    s.pan[0] = pan[0], s.pan[1] = pan[1];
  }
  if (j.contains("zoom")) s.zoom = number_in(j["zoom"], path + ".zoom", 1e-3f, 1e3f, "0.001..1000");
  if (j.contains("rotation")) s.rotation = number(j["rotation"], path + ".rotation");
  return s;
}

Ellipsoid parse_ellipsoid(const Json& j, const std::string& path) {
  only_keys(j, path, {"center", "radii", "falloff"});
  if (!j.contains("center") || !j.contains("radii")) refuse(path, "needs center and radii");
  Ellipsoid e;
  e.center = numbers<3>(j["center"], path + ".center");
  e.radii = numbers<3>(j["radii"], path + ".radii");
  for (float r : e.radii)
    if (!(r > 0)) refuse(path + ".radii", "must be > 0");
  if (j.contains("falloff")) e.falloff = number_in(j["falloff"], path + ".falloff", 0, 100, "0..100");
  return e;
}

ObjectOverride parse_object(const Json& j, const std::string& path) {
  only_keys(j, path,
            {"name", "visible", "cutaway", "opacity", "render_scale", "ambient", "diffuse", "silhouette_rgb",
             "silhouette_strength"});
  if (!j.contains("name") || !j["name"].is_string() || j["name"].get<std::string>().empty())
    refuse(path + ".name", "must be a non-empty string");
  ObjectOverride o;
  o.name = j["name"].get<std::string>();
  if (o.name.size() >= 48) refuse(path + ".name", "an object name has at most 47 bytes");
  if (j.contains("visible")) o.visible = boolean(j["visible"], path + ".visible");
  if (j.contains("cutaway")) o.cutaway = boolean(j["cutaway"], path + ".cutaway");
  if (j.contains("opacity")) o.opacity = number_in(j["opacity"], path + ".opacity", 0, 1024, "0..1024");
  if (j.contains("render_scale"))
    o.render_scale = number_in(j["render_scale"], path + ".render_scale", 1.0f / 64, 4096, "1/64..4096");
  if (j.contains("ambient")) o.ambient = number_in(j["ambient"], path + ".ambient", 0, 16, "0..16");
  if (j.contains("diffuse")) o.diffuse = number_in(j["diffuse"], path + ".diffuse", 0, 16, "0..16");
  if (j.contains("silhouette_rgb")) {
    o.silhouette_rgb = numbers<3>(j["silhouette_rgb"], path + ".silhouette_rgb");
    for (float c : *o.silhouette_rgb)
      if (!(c >= 0 && c <= 1)) refuse(path + ".silhouette_rgb", "must be 0..1");
  }
  if (j.contains("silhouette_strength"))
    o.silhouette_strength = number_in(j["silhouette_strength"], path + ".silhouette_strength", 0, 1, "0..1");
  return o;
}

NamedView parse_named(const Json& j, const std::string& path) {
  only_keys(j, path,
            {"name", "mode", "camera", "orbit", "plane", "slice", "clip_planes", "ellipsoid", "objects", "light",
             "background", "sample_distance"});
  NamedView v;
  if (!j.contains("name") || !j["name"].is_string()) refuse(path + ".name", "must be a string");
  v.name = j["name"].get<std::string>();
  if (std::string p = name_problem(v.name); !p.empty()) refuse(path + ".name", p);
  if (!j.contains("mode") || !j["mode"].is_string()) refuse(path + ".mode", "must be \"slice\" or \"volume\"");
  const std::string mode = j["mode"].get<std::string>();
  if (mode != "slice" && mode != "volume")
    refuse(path + ".mode", "must be \"slice\" or \"volume\", not \"" + mode + "\"");
  v.slice = mode == "slice";
  if (j.contains("camera") && j.contains("orbit")) refuse(path, "has both camera and orbit; give one");
  if (j.contains("camera")) v.camera = parse_camera(j["camera"], path + ".camera");
  if (j.contains("orbit")) v.orbit = parse_orbit(j["orbit"], path + ".orbit");
  if (j.contains("plane")) v.plane = parse_plane(j["plane"], path + ".plane");
  if (j.contains("slice")) v.slice_view = parse_slice(j["slice"], path + ".slice");
  if (j.contains("clip_planes")) {
    const Json& c = j["clip_planes"];
    if (!c.is_array() || c.size() > 4) refuse(path + ".clip_planes", "must be an array of at most 4 planes");
    for (size_t i = 0; i < c.size(); ++i)
      v.clip_planes.push_back(parse_plane(c[i], path + ".clip_planes[" + std::to_string(i) + "]"));
  }
  if (j.contains("ellipsoid")) v.ellipsoid = parse_ellipsoid(j["ellipsoid"], path + ".ellipsoid");
  if (j.contains("objects")) {
    const Json& o = j["objects"];
    if (!o.is_array() || o.size() > pack::kMaxObjects)
      refuse(path + ".objects", "must be an array of at most 255 objects");
    std::set<std::string> seen;
    for (size_t i = 0; i < o.size(); ++i) {
      const std::string at = path + ".objects[" + std::to_string(i) + "]";
      v.objects.push_back(parse_object(o[i], at));
      if (!seen.insert(v.objects.back().name).second)
        refuse(at + ".name", "names object '" + v.objects.back().name + "' twice");
    }
  }
  if (j.contains("light")) {
    const Json& l = j["light"];
    only_keys(l, path + ".light", {"direction", "view_relative"});
    if (!l.contains("direction")) refuse(path + ".light", "needs direction");
    Light light;
    light.direction = nonzero3(l["direction"], path + ".light.direction");
    if (l.contains("view_relative")) light.view_relative = boolean(l["view_relative"], path + ".light.view_relative");
    v.light = light;
  }
  if (j.contains("background")) {
    const auto bg = numbers<4>(j["background"], path + ".background");
    for (float c : bg)
      if (!(c >= 0 && c <= 1)) refuse(path + ".background", "must be 0..1");
    v.background = bg;
  }
  if (j.contains("sample_distance"))
    v.sample_distance = number_in(j["sample_distance"], path + ".sample_distance", 0.05f, 8, "0.05..8 voxels");
  return v;
}

Json parse_json(std::string_view text, const std::string& where) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    refuse(where, std::string("not valid JSON: ") + e.what());
  }
}

Json vec(const float* v, size_t n) {
  Json a = Json::array();
  for (size_t i = 0; i < n; ++i) a.push_back(v[i]);
  return a;
}
Json vec(const Vec3& v) { return vec(v.data(), 3); }
Json plane_json(const Plane& p) { return Json{{"point", vec(p.point)}, {"normal", vec(p.normal)}}; }

Json view_json(const NamedView& v) {
  Json j{{"name", v.name}, {"mode", v.slice ? "slice" : "volume"}};
  if (v.camera)
    j["camera"] = Json{{"eye", vec(v.camera->eye)},
                       {"target", vec(v.camera->target)},
                       {"up", vec(v.camera->up)},
                       {"fov", v.camera->fov}};
  if (v.orbit) j["orbit"] = Json{{"yaw", v.orbit->yaw}, {"pitch", v.orbit->pitch}, {"distance", v.orbit->distance}};
  if (v.plane) j["plane"] = plane_json(*v.plane);
  if (v.slice_view)
    j["slice"] =
        Json{{"pan", vec(v.slice_view->pan, 2)}, {"zoom", v.slice_view->zoom}, {"rotation", v.slice_view->rotation}};
  if (!v.clip_planes.empty()) {
    j["clip_planes"] = Json::array();
    for (const auto& p : v.clip_planes) j["clip_planes"].push_back(plane_json(p));
  }
  if (v.ellipsoid)
    j["ellipsoid"] = Json{
        {"center", vec(v.ellipsoid->center)}, {"radii", vec(v.ellipsoid->radii)}, {"falloff", v.ellipsoid->falloff}};
  if (!v.objects.empty()) {
    j["objects"] = Json::array();
    for (const auto& o : v.objects) {
      Json oj{{"name", o.name}};
      if (o.visible) oj["visible"] = *o.visible;
      if (o.cutaway) oj["cutaway"] = *o.cutaway;
      if (o.opacity) oj["opacity"] = *o.opacity;
      if (o.render_scale) oj["render_scale"] = *o.render_scale;
      if (o.ambient) oj["ambient"] = *o.ambient;
      if (o.diffuse) oj["diffuse"] = *o.diffuse;
      if (o.silhouette_rgb) oj["silhouette_rgb"] = vec(*o.silhouette_rgb);
      if (o.silhouette_strength) oj["silhouette_strength"] = *o.silhouette_strength;
      j["objects"].push_back(oj);
    }
  }
  if (v.light) j["light"] = Json{{"direction", vec(v.light->direction)}, {"view_relative", v.light->view_relative}};
  if (v.background) j["background"] = vec(v.background->data(), 4);
  if (v.sample_distance) j["sample_distance"] = *v.sample_distance;
  return j;
}

template <class F>
auto guarded(F&& f) -> Result<decltype(f())> {
  try {
    return f();
  } catch (const SchemaError& e) {
    return make_error(e.code, e.message);
  } catch (const std::exception& e) {
    return make_error(Errc::bad_input, e.what());
  }
}

}  // namespace

const NamedView* ViewSet::find(std::string_view name) const {
  for (const auto& v : views)
    if (v.name == name) return &v;
  return nullptr;
}
NamedView* ViewSet::find(std::string_view name) {
  return const_cast<NamedView*>(static_cast<const ViewSet*>(this)->find(name));
}

Result<ViewSet> parse_views(std::string_view json, std::string_view where) {
  return guarded([&] {
    const std::string w(where);
    const Json j = parse_json(json, w);
    only_keys(j, w, {"version", "views"});
    if (!j.contains("version") || !j["version"].is_number_integer()) refuse(w + ".version", "must be an integer");
    if (j["version"].get<int64_t>() != int64_t(pack::kViewSchemaVersion))
      refuse(w + ".version", "is " + j["version"].dump() + "; this reader knows version 1", Errc::unsupported_version);
    ViewSet set;
    if (!j.contains("views")) return set;
    const Json& vs = j["views"];
    if (!vs.is_array() || vs.size() > pack::kMaxViews) refuse(w + ".views", "must be an array of at most 1024 views");
    for (size_t i = 0; i < vs.size(); ++i) {
      const std::string at = w + ".views[" + std::to_string(i) + "]";
      NamedView v = parse_named(vs[i], at);
      if (set.find(v.name)) refuse(at + ".name", "'" + v.name + "' is the name of an earlier view");
      set.views.push_back(std::move(v));
    }
    return set;
  });
}

Result<NamedView> parse_view(std::string_view json, std::string_view where) {
  return guarded([&] { return parse_named(parse_json(json, std::string(where)), std::string(where)); });
}

std::string to_json(const NamedView& view) { return view_json(view).dump(); }

std::string to_json(const ViewSet& set) {
  Json j{{"version", pack::kViewSchemaVersion}, {"views", Json::array()}};
  for (const auto& v : set.views) j["views"].push_back(view_json(v));
  return j.dump();
}

std::string check_new_name(const ViewSet& set, std::string_view name) {
  if (std::string p = name_problem(name); !p.empty()) return p;
  if (set.find(name)) return "the pack already has a view named '" + std::string(name) + "'";
  return {};
}

Result<ViewSet> read_views(const PackReader& reader) {
  const auto* e = reader.find(pack::kKindViews);
  if (!e) return ViewSet{};
  if (e->raw_size > pack::kMaxViewSectionBytes)
    return make_error(Errc::corrupt,
                      "VIEW: " + std::to_string(e->raw_size) + " bytes, more than the 4 MiB a VIEW may hold");
  auto data = reader.read(*e, true);
  if (!data) return std::move(data).error();
  const auto bytes = data->bytes();
  return parse_views(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), "VIEW");
}

SectionShape view_section_shape() { return SectionShape{}; }

}  // namespace limner::views

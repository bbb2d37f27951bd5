// The VIEW section (SPEC.md "VIEW"): named views of a pack, as a small strict JSON schema.
// Parsing refuses unknown keys, wrong types and out-of-range values with the JSON path
// ("VIEW: views[1].camera.eye: ..."), so a second implementation can follow SPEC.md alone.
// It lives outside format/ because it needs a JSON parser (nlohmann-json), which the format
// library does not take; the player tool and the baker both link it.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "limner/pack.h"
#include "limner/result.h"

namespace limner::views {

using Vec3 = std::array<float, 3>;

struct Camera {  // perspective camera, world mm
  Vec3 eye{}, target{}, up{0, 0, 1};
  float fov = 30;  // vertical, degrees, (0, 180)
};
struct Orbit {  // around the volume centre (limner_set_orbit); written by hand in recipes
  float yaw = 60, pitch = 25, distance = 1;
};
struct Plane {
  Vec3 point{}, normal{0, 0, 1};  // normal non-zero
};
struct SliceView {
  float pan[2] = {0, 0};
  float zoom = 1;  // > 0
  float rotation = 0;
};
struct Ellipsoid {
  Vec3 center{}, radii{1, 1, 1};  // radii > 0
  float falloff = 0.2f;           // >= 0
};
struct Light {
  Vec3 direction{-0.4f, 0.6f, 1.0f};  // non-zero
  bool view_relative = true;
};
// Fields that differ from the pack's OBJS record for the object of this name.
struct ObjectOverride {
  std::string name;
  std::optional<bool> visible, cutaway;
  std::optional<float> opacity, render_scale, ambient, diffuse, silhouette_strength;
  std::optional<Vec3> silhouette_rgb;
};

// Absent (nullopt, empty) fields keep the renderer's defaults.
struct NamedView {
  std::string name;    // 1..kMaxViewNameBytes UTF-8 bytes, no control characters, unique
  bool slice = false;  // "mode": "slice" or "volume"
  std::optional<Camera> camera;
  std::optional<Orbit> orbit;  // at most one of camera and orbit
  std::optional<Plane> plane;
  std::optional<SliceView> slice_view;
  std::vector<Plane> clip_planes;  // 0..4, removing the side the normal points to
  std::optional<Ellipsoid> ellipsoid;
  std::vector<ObjectOverride> objects;  // unique names
  std::optional<Light> light;
  std::optional<std::array<float, 4>> background;  // RGBA 0..1
  std::optional<float> sample_distance;            // voxels, 0.05..8
};

struct ViewSet {
  std::vector<NamedView> views;
  const NamedView* find(std::string_view name) const;
  NamedView* find(std::string_view name);
};

// The schema, both ways. `where` prefixes messages (e.g. "VIEW" or "recipe views").
Result<ViewSet> parse_views(std::string_view json, std::string_view where = "VIEW");
Result<NamedView> parse_view(std::string_view json, std::string_view where);  // one view object
std::string to_json(const ViewSet& set);
std::string to_json(const NamedView& view);

// "" when `name` is a valid new name for `set`, else why not (one line).
std::string check_new_name(const ViewSet& set, std::string_view name);

// The pack's views: empty without a VIEW section; an error naming VIEW and the field otherwise.
Result<ViewSet> read_views(const PackReader& reader);
// The VIEW section's shape for PackWriter::add / SectionChange.
SectionShape view_section_shape();

}  // namespace limner::views

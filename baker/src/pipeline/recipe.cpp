// Recipe parsing and validation: every problem is collected with its JSON path, so the author
// fixes them all in one go, before any heavy work starts.
#include "limner/recipe.h"
#include "limner/pack_format.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace limner {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

class Checker {
 public:
  explicit Checker(std::string base_dir) : base_dir_(std::move(base_dir)) {}

  void problem(const std::string& path, const std::string& what) { problems_.push_back(path + ": " + what); }
  const std::vector<std::string>& problems() const { return problems_; }

  // Reports keys of `obj` that are not in `allowed` (typos).
  void known_keys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) {
    for (const auto& [key, value] : obj.items()) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || key == a;
      if (!ok) problem(join(path, key), "unknown key");
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  bool number(const json& v, const std::string& path, float lo, float hi, float& out) {
    if (!v.is_number()) return problem(path, "expected a number"), false;
    const double d = v.get<double>();
    if (!std::isfinite(d) || d < lo || d > hi) {
      std::ostringstream s;
      s << "must be in [" << lo << ", " << hi << "], got " << v.dump();
      return problem(path, s.str()), false;
    }
    out = float(d);
    return true;
  }

  bool integer(const json& v, const std::string& path, int64_t lo, int64_t hi, int64_t& out) {
    if (!v.is_number_integer()) return problem(path, "expected an integer, got " + v.dump()), false;
    const int64_t i = v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX) ? INT64_MAX : v.get<int64_t>();
    if (i < lo || i > hi) {
      return problem(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump()),
             false;
    }
    out = i;
    return true;
  }

  bool string(const json& v, const std::string& path, std::string& out) {
    if (!v.is_string() || v.get<std::string>().empty()) return problem(path, "expected a non-empty string"), false;
    out = v.get<std::string>();
    return true;
  }

  // A file path relative to the recipe folder, which must name a readable regular file.
  bool file(const json& v, const std::string& path, std::string& out) {
    std::string raw;
    if (!string(v, path, raw)) return false;
    fs::path p(raw);
    if (p.is_relative()) p = fs::path(base_dir_) / p;
    std::error_code ec;
    p = fs::weakly_canonical(p, ec);
    out = p.string();
    if (!fs::is_regular_file(p, ec)) return problem(path, "file not found: " + out), false;
    std::ifstream probe(p, std::ios::binary);
    if (!probe) return problem(path, "file not readable: " + out), false;
    return true;
  }

  bool int_array(const json& v, const std::string& path, size_t n, std::vector<int64_t>& out) {
    if (!v.is_array() || v.size() != n)
      return problem(path, "expected an array of " + std::to_string(n) + " integers"), false;
    out.clear();
    bool ok = true;
    for (size_t i = 0; i < n; ++i) {
      int64_t x = 0;
      ok = integer(v[i], path + "[" + std::to_string(i) + "]", -(int64_t(1) << 31), int64_t(1) << 31, x) && ok;
      out.push_back(x);
    }
    return ok;
  }

 private:
  std::string base_dir_;
  std::vector<std::string> problems_;
};

void parse_sample(Checker& c, const json& v, const std::string& path, ObjectSpec& o, bool segmented) {
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "example")
      o.sample.source = SampleSpec::Source::example;
    else if (s == "scan")
      o.sample.source = SampleSpec::Source::scan;
    else if (s != "auto")
      c.problem(path, "expected \"auto\", \"scan\", \"example\" or an object, got " + v.dump());
    o.sample.kind = SampleSpec::Kind::automatic;
    return;
  }
  if (!v.is_object()) return c.problem(path, "expected \"auto\", \"scan\", \"example\" or an object");
  c.known_keys(v, path, {"volume", "labels", "label", "box", "auto", "guided"});
  // A box, a label or another volume names the scan's sample.
  if (v.contains("label") || v.contains("box") || v.contains("volume")) o.sample.source = SampleSpec::Source::scan;
  if (v.contains("guided")) {
    if (!v["guided"].is_boolean())
      c.problem(path + ".guided", "expected true or false");
    else if (v["guided"].get<bool>())
      o.sample.source = SampleSpec::Source::guided;
  }
  if (v.contains("volume")) c.file(v["volume"], path + ".volume", o.sample.volume);
  if (v.contains("labels")) c.file(v["labels"], path + ".labels", o.sample.labels);
  const int kinds = int(v.contains("label")) + int(v.contains("box")) + int(v.contains("auto"));
  if (kinds > 1) c.problem(path, "give only one of \"label\", \"box\" and \"auto\"");
  if (v.contains("label")) {
    o.sample.kind = SampleSpec::Kind::label;
    int64_t l = 0;
    if (c.integer(v["label"], path + ".label", 1, INT32_MAX, l)) o.sample.label = int32_t(l);
    if (!segmented && o.sample.labels.empty())
      c.problem(path + ".label", "needs a label volume (recipe \"labels\" or sample \"labels\")");
  } else if (v.contains("box")) {
    o.sample.kind = SampleSpec::Kind::box;
    std::vector<int64_t> b;
    if (c.int_array(v["box"], path + ".box", 6, b)) {
      if (b[0] < 0 || b[1] < 0 || b[2] < 0) c.problem(path + ".box", "origin must not be negative");
      if (b[3] <= 0 || b[4] <= 0 || b[5] <= 0) c.problem(path + ".box", "size must be positive");
      o.sample.box.origin = {b[0], b[1], b[2]};
      o.sample.box.size = {b[3], b[4], b[5]};
    }
  } else {
    if (v.contains("auto") && v["auto"] != true) c.problem(path + ".auto", "expected true");
    o.sample.kind = SampleSpec::Kind::automatic;
  }
  if (!o.sample.labels.empty() && o.sample.volume.empty()) c.problem(path + ".labels", "needs \"volume\" beside it");
}

void parse_example(Checker& c, const json& v, const std::string& path, ObjectSpec& o) {
  ExampleSpec e;
  if (v.is_string()) {
    if (c.file(v, path, e.image)) o.example = e;
    return;
  }
  if (!v.is_object()) return c.problem(path, "expected an image path or an object {\"image\": ...}");
  c.known_keys(v, path, {"image", "crop", "mask", "pixel_mm"});
  if (v.contains("pixel_mm")) c.number(v["pixel_mm"], path + ".pixel_mm", 1e-4f, 1e3f, e.pixel_mm);
  if (!v.contains("image"))
    c.problem(path + ".image", "missing");
  else
    c.file(v["image"], path + ".image", e.image);
  if (v.contains("crop")) {
    std::vector<int64_t> b;
    if (c.int_array(v["crop"], path + ".crop", 4, b)) {
      if (b[0] < 0 || b[1] < 0) c.problem(path + ".crop", "origin must not be negative");
      if (b[2] <= 0 || b[3] <= 0) c.problem(path + ".crop", "size must be positive");
      e.crop = std::array<int, 4>{int(b[0]), int(b[1]), int(b[2]), int(b[3])};
    }
  }
  if (v.contains("mask")) c.file(v["mask"], path + ".mask", e.mask);
  if (v.contains("crop") && v.contains("mask")) c.problem(path, "give \"crop\" or \"mask\", not both");
  o.example = e;
}

void parse_object(Checker& c, const json& v, const std::string& path, ObjectSpec& o, bool segmented) {
  if (!v.is_object()) return c.problem(path, "expected an object");
  c.known_keys(v, path,
               {"name", "label", "labels", "value_range", "sample", "example", "cube_size", "render_scale", "ambient",
                "diffuse", "silhouette", "opacity", "visible", "cubes_from", "comment"});
  if (!v.contains("name"))
    c.problem(path + ".name", "missing");
  else if (c.string(v["name"], path + ".name", o.name) && o.name.size() >= sizeof(pack::ObjectParams::name))
    c.problem(path + ".name", "longer than " + std::to_string(sizeof(pack::ObjectParams::name) - 1) + " bytes");

  const int kinds = int(v.contains("label")) + int(v.contains("labels")) + int(v.contains("value_range"));
  if (kinds != 1) c.problem(path, "give exactly one of \"label\", \"labels\" and \"value_range\"");
  if (v.contains("label")) {
    int64_t l = 0;
    if (c.integer(v["label"], path + ".label", 1, INT32_MAX, l)) o.labels = {int32_t(l)};
  }
  if (v.contains("labels")) {
    const json& ls = v["labels"];
    if (!ls.is_array() || ls.empty())
      c.problem(path + ".labels", "expected a non-empty array of labels");
    else
      for (size_t i = 0; i < ls.size(); ++i) {
        int64_t l = 0;
        if (c.integer(ls[i], path + ".labels[" + std::to_string(i) + "]", 1, INT32_MAX, l))
          o.labels.push_back(int32_t(l));
      }
  }
  if ((v.contains("label") || v.contains("labels")) && !segmented)
    c.problem(path + (v.contains("label") ? ".label" : ".labels"), "the recipe has no \"labels\" volume");
  if (v.contains("value_range")) {
    const json& r = v["value_range"];
    if (!r.is_array() || r.size() != 2)
      c.problem(path + ".value_range", "expected [lo, hi]");
    else if (c.number(r[0], path + ".value_range[0]", -3e38f, 3e38f, o.value_lo) &&
             c.number(r[1], path + ".value_range[1]", -3e38f, 3e38f, o.value_hi) && !(o.value_lo < o.value_hi))
      c.problem(path + ".value_range", "lo must be below hi");
    o.by_value_range = true;
    if (segmented) c.problem(path + ".value_range", "a segmented recipe defines objects by label");
  }

  if (v.contains("cubes_from")) {
    std::string ref;
    if (c.string(v["cubes_from"], path + ".cubes_from", ref)) {
      const auto hash = ref.rfind('#');
      if (hash == std::string::npos || hash == 0 || hash + 1 == ref.size()) {
        c.problem(path + ".cubes_from", "expected \"PACK.limner#object\", got \"" + ref + "\"");
      } else {
        o.cubes_from_name = ref.substr(hash + 1);
        c.file(json(ref.substr(0, hash)), path + ".cubes_from", o.cubes_from_pack);
      }
    }
    if (v.contains("sample")) c.problem(path + ".sample", "conflicts with \"cubes_from\" (the cubes are not baked)");
    if (v.contains("example")) c.problem(path + ".example", "conflicts with \"cubes_from\" (the cubes are not baked)");
  }
  if (v.contains("sample")) parse_sample(c, v["sample"], path + ".sample", o, segmented);
  if (v.contains("example")) parse_example(c, v["example"], path + ".example", o);
  if (!o.example && (o.sample.source == SampleSpec::Source::example || o.sample.source == SampleSpec::Source::guided))
    c.problem(path + ".sample", "a solid from the example needs an \"example\"");

  int64_t cube = 0;
  if (v.contains("cube_size") && c.integer(v["cube_size"], path + ".cube_size", 4, 64, cube)) o.cube_size = int(cube);
  if (v.contains("render_scale")) c.number(v["render_scale"], path + ".render_scale", 0.25f, 64.f, o.render_scale);
  if (v.contains("ambient")) c.number(v["ambient"], path + ".ambient", 0.f, 1.f, o.ambient);
  if (v.contains("diffuse")) c.number(v["diffuse"], path + ".diffuse", 0.f, 1.f, o.diffuse);
  if (v.contains("opacity")) c.number(v["opacity"], path + ".opacity", 0.f, 1.f, o.opacity);
  if (v.contains("visible")) {
    if (!v["visible"].is_boolean())
      c.problem(path + ".visible", "expected true or false");
    else
      o.visible = v["visible"].get<bool>();
  }
  if (v.contains("silhouette")) {
    const json& s = v["silhouette"];
    const std::string sp = path + ".silhouette";
    if (!s.is_object()) {
      c.problem(sp, "expected {\"colour\": [r,g,b], \"strength\": s}");
    } else {
      c.known_keys(s, sp, {"colour", "color", "strength"});
      const char* key = s.contains("colour") ? "colour" : "color";
      if (s.contains(key)) {
        const json& rgb = s[key];
        if (!rgb.is_array() || rgb.size() != 3)
          c.problem(sp + "." + key, "expected [r, g, b] in [0, 1]");
        else
          for (int i = 0; i < 3; ++i)
            c.number(rgb[i], sp + "." + key + "[" + std::to_string(i) + "]", 0.f, 1.f, o.silhouette_rgb[i]);
      }
      if (s.contains("strength")) c.number(s["strength"], sp + ".strength", 0.f, 1.f, o.silhouette_strength);
    }
  }

  // What determines the cubes: everything but the render parameters.
  json key;
  for (const char* k : {"label", "labels", "value_range", "sample", "example", "cube_size", "cubes_from"})
    if (v.contains(k)) key[k] = v[k];
  key["cube_size"] = o.cube_size;
  o.cube_settings_json = key.dump();
}

// The atlas stacks every object's cube set along z: 3 colours (81 cubes) unless that would be
// deeper than every player's 3D textures, then 2 (16 cubes); a recipe's own choice must fit.
void choose_colours(Checker& c, const json& root, Recipe& r) {
  uint32_t slot = 1;
  for (const ObjectSpec& o : r.objects) slot = std::max(slot, uint32_t(o.cube_size) + 2);
  auto depth = [&](int k) { return uint64_t(r.objects.size()) * pack::atlas_layers(uint32_t(k)) * slot; };
  const bool given = root.contains("settings") && root["settings"].is_object() && root["settings"].contains("colours");
  if (!given) {
    r.settings.colours = depth(3) <= pack::kPortable3DTextureSize ? 3 : 2;
  } else if (depth(r.settings.colours) > pack::kPortable3DTextureSize) {
    c.problem("settings.colours", std::to_string(r.settings.colours) + " colours give " +
                                      std::to_string(pack::cube_count(uint32_t(r.settings.colours))) +
                                      " cubes per object: " + std::to_string(r.objects.size()) +
                                      " objects need an atlas " + std::to_string(depth(r.settings.colours)) +
                                      " texels deep, over the " + std::to_string(pack::kPortable3DTextureSize) +
                                      " players take; use fewer colours");
  }
}

void parse_settings(Checker& c, const json& v, RecipeSettings& s) {
  if (!v.is_object()) return c.problem("settings", "expected an object");
  c.known_keys(
      v, "settings",
      {"seed", "edges", "threshold", "compression", "max_clusters", "example_pixels", "colours", "opacity_entries"});
  int64_t colours = 0;
  if (v.contains("colours") && c.integer(v["colours"], "settings.colours", 2, 4, colours)) s.colours = int(colours);
  int64_t count = 0;
  if (v.contains("max_clusters") && c.integer(v["max_clusters"], "settings.max_clusters", 1, 12, count))
    s.max_clusters = int(count);
  if (v.contains("example_pixels") && c.integer(v["example_pixels"], "settings.example_pixels", 1024, 1 << 26, count))
    s.example_pixels = int(count);
  // 2048: the smallest GL_MAX_TEXTURE_SIZE of GLES 3.0, the width of the runtime's table texture.
  if (v.contains("opacity_entries") && c.integer(v["opacity_entries"], "settings.opacity_entries", 2, 2048, count))
    s.opacity_entries = int(count);
  int64_t seed = 0;
  if (v.contains("seed") && c.integer(v["seed"], "settings.seed", 0, INT64_MAX, seed)) s.seed = uint64_t(seed);
  if (v.contains("edges")) {
    std::string e;
    if (c.string(v["edges"], "settings.edges", e)) {
      if (e != "volumes" && e != "factor" && e != "none")
        c.problem("settings.edges", "expected \"volumes\", \"factor\" or \"none\", got \"" + e + "\"");
      else
        s.edges = e;
    }
  }
  if (v.contains("threshold") && c.number(v["threshold"], "settings.threshold", 0.f, 1.f, s.threshold) &&
      (s.threshold <= 0.f || s.threshold >= 1.f))
    c.problem("settings.threshold", "must be in (0, 1)");
  if (v.contains("compression")) {
    std::string e;
    if (c.string(v["compression"], "settings.compression", e)) {
      if (e == "none")
        s.compression = pack::kCodecNone;
      else if (e == "zstd")
        s.compression = pack::kCodecZstd;
      else
        c.problem("settings.compression", "expected \"none\" or \"zstd\", got \"" + e + "\"");
    }
  }
}

}  // namespace

// "views": the VIEW schema's array (SPEC.md "VIEW"), checked by the same parser players use.
void parse_views(Checker& c, const json& v, Recipe& r) {
  if (!v.is_array()) return c.problem("views", "expected an array of views");
  auto set = views::parse_views(json{{"version", pack::kViewSchemaVersion}, {"views", v}}.dump(), "recipe");
  if (!set.ok()) {  // "recipe.views[0].mode: ..." -> problem "views[0].mode", "..."
    std::string m = set.error().message;
    if (m.rfind("recipe.", 0) == 0) m.erase(0, 7);
    const size_t colon = m.find(": ");
    return colon == std::string::npos ? c.problem("views", m) : c.problem(m.substr(0, colon), m.substr(colon + 2));
  }
  r.views = std::move(set->views);
  for (size_t i = 0; i < r.views.size(); ++i)
    for (size_t k = 0; k < r.views[i].objects.size(); ++k) {
      const std::string& name = r.views[i].objects[k].name;
      const bool known =
          std::any_of(r.objects.begin(), r.objects.end(), [&](const ObjectSpec& o) { return o.name == name; });
      if (!known)
        c.problem("views[" + std::to_string(i) + "].objects[" + std::to_string(k) + "].name",
                  "\"" + name + "\" is not an object of this recipe");
    }
}

Result<Recipe> parse_recipe(std::string_view json_text, const std::string& base_dir, const std::string& origin) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception& e) {
    return make_error(Errc::bad_input, origin + ": not valid JSON: " + e.what());
  }
  Checker c(base_dir);
  Recipe r;
  if (!root.is_object()) return make_error(Errc::bad_input, origin + ": expected a JSON object at the top");
  c.known_keys(root, "", {"volume", "labels", "objects", "settings", "comment", "grouping", "views"});
  if (!root.contains("volume"))
    c.problem("volume", "missing");
  else
    c.file(root["volume"], "volume", r.volume);
  const bool segmented = root.contains("labels");
  if (segmented) c.file(root["labels"], "labels", r.labels);
  if (root.contains("settings")) parse_settings(c, root["settings"], r.settings);

  if (!root.contains("objects"))
    c.problem("objects", "missing");
  else if (!root["objects"].is_array() || root["objects"].empty())
    c.problem("objects", "expected a non-empty array");
  else {
    const json& objs = root["objects"];
    r.objects.resize(objs.size());
    for (size_t i = 0; i < objs.size(); ++i)
      parse_object(c, objs[i], "objects[" + std::to_string(i) + "]", r.objects[i], segmented);
    std::set<std::string> names;
    std::set<int32_t> labels;
    for (size_t i = 0; i < r.objects.size(); ++i) {
      const std::string p = "objects[" + std::to_string(i) + "]";
      if (!r.objects[i].name.empty() && !names.insert(r.objects[i].name).second)
        c.problem(p + ".name", "\"" + r.objects[i].name + "\" is used by an earlier object");
      for (int32_t l : r.objects[i].labels)
        if (!labels.insert(l).second) c.problem(p, "label " + std::to_string(l) + " belongs to an earlier object");
    }
    if (r.objects.size() > pack::kMaxObjects)
      c.problem("objects", std::to_string(r.objects.size()) + " objects, more than the " +
                               std::to_string(pack::kMaxObjects) + " a pack holds");
  }

  if (root.contains("views")) parse_views(c, root["views"], r);
  choose_colours(c, root, r);

  if (!c.problems().empty()) {
    std::string msg = origin + ": " + std::to_string(c.problems().size()) + " problem(s):";
    for (const auto& p : c.problems()) msg += "\n  " + p;
    return make_error(Errc::bad_input, msg);
  }
  json settings = {{"seed", r.settings.seed},
                   {"edges", r.settings.edges},
                   {"threshold", r.settings.threshold},
                   {"max_clusters", r.settings.max_clusters},
                   {"example_pixels", r.settings.example_pixels},
                   {"colours", r.settings.colours},
                   {"compression", r.settings.compression == pack::kCodecZstd ? "zstd" : "none"}};
  r.settings_json = settings.dump();
  r.canonical_json = root.dump();
  return r;
}

Result<Recipe> load_recipe(const std::string& path) {
  std::error_code exists_ec;
  if (!fs::exists(path, exists_ec)) return make_error(Errc::not_found, path + ": no such recipe file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(Errc::io_error, path + ": cannot read recipe");
  std::stringstream ss;
  ss << in.rdbuf();
  std::error_code ec;
  const std::string dir = fs::absolute(fs::path(path), ec).parent_path().string();
  auto r = parse_recipe(ss.str(), dir, path);
  if (r.ok()) r->path = fs::absolute(fs::path(path), ec).string();
  return r;
}

}  // namespace limner

// Writes a pack whose MASK holds the per-object level sets, extracts that section's bytes from the
// pack file to OUT_DIR/masks.vdb and the label volume's own figures to OUT_DIR/expected.json, for
// check_vdb_masks.py to compare through pyopenvdb.
//   mask_vdb_export OUT_DIR            synthetic labels (duplicate names, a 1-voxel object, an
//                                      object on every face of the volume, an empty object)
//   mask_vdb_export OUT_DIR RECIPE     the recipe's labels grouped into its objects, as the bake does
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>

#include "limner/pack.h"
#include "limner/pipeline.h"
#include "limner/recipe.h"
#include "pipeline/pipeline_internal.h"

namespace limner {
namespace {

struct Labelled {
  std::array<int64_t, 3> dims{};
  std::array<float, 3> spacing{};
  std::vector<uint16_t> object_of_voxel;
  std::vector<MaskObject> objects;
};

Labelled synthetic() {
  Labelled s;
  s.dims = {37, 29, 23};
  s.spacing = {0.8f, 1.f, 1.7f};
  s.objects = {{"skin", 5}, {"bone", 17}, {"bone", 3}, {"dot", 200}, {"border", 9}, {"empty", 42}};
  s.object_of_voxel.assign(size_t(s.dims[0] * s.dims[1] * s.dims[2]), 0);
  size_t v = 0;
  for (int64_t z = 0; z < s.dims[2]; ++z)
    for (int64_t y = 0; y < s.dims[1]; ++y)
      for (int64_t x = 0; x < s.dims[0]; ++x, ++v) {
        const int64_t dx = x - 18, dy = y - 14, dz = z - 11;
        const int64_t r2 = dx * dx + dy * dy + 4 * dz * dz;
        uint16_t o = 0;
        if (x == 0 || y == 0 || z == 0 || x == s.dims[0] - 1 || y == s.dims[1] - 1 || z == s.dims[2] - 1)
          o = 5;
        else if (r2 < 49)
          o = x < 18 ? 2 : 3;
        else if (r2 < 144)
          o = 1;
        if (x == 30 && y == 5 && z == 4) o = 4;
        s.object_of_voxel[v] = o;
      }
  return s;
}

Result<Labelled> from_recipe(const std::string& path) {
  auto recipe = load_recipe(path);
  if (!recipe.ok()) return recipe.error();
  detail::Inputs in;
  if (auto st = detail::load_inputs(*recipe, in); !st.ok()) return st.error();
  if (in.object_of_voxel.empty()) return make_error(Errc::bad_input, path + ": the recipe has no labels");
  Labelled s;
  s.dims = in.volume.grid.dims;
  s.spacing = in.volume.grid.spacing;
  s.object_of_voxel = std::move(in.object_of_voxel);
  for (size_t i = 0; i < recipe->objects.size(); ++i) s.objects.push_back({recipe->objects[i].name, uint32_t(i + 1)});
  return s;
}

// Per object with voxels: the grid name SPEC.md gives it, its label, voxel count and bounds.
nlohmann::json expected(const Labelled& s, float background) {
  std::vector<int64_t> count(s.objects.size(), 0);
  std::vector<std::array<int64_t, 6>> box(s.objects.size(), {INT64_MAX, INT64_MAX, INT64_MAX, -1, -1, -1});
  size_t v = 0;
  for (int64_t z = 0; z < s.dims[2]; ++z)
    for (int64_t y = 0; y < s.dims[1]; ++y)
      for (int64_t x = 0; x < s.dims[0]; ++x, ++v)
        if (const uint16_t o = s.object_of_voxel[v]) {
          ++count[o - 1];
          const std::array<int64_t, 3> p{x, y, z};
          for (size_t a = 0; a < 3; ++a)
            box[o - 1][a] = std::min(box[o - 1][a], p[a]), box[o - 1][a + 3] = std::max(box[o - 1][a + 3], p[a]);
        }
  nlohmann::json grids = nlohmann::json::array();
  std::set<std::string> taken;
  for (size_t o = 0; o < s.objects.size(); ++o) {
    if (count[o] == 0) continue;
    std::string name = s.objects[o].name;
    for (int i = 2; !taken.insert(name).second; ++i) name = s.objects[o].name + "#" + std::to_string(i);
    grids.push_back({{"name", name},
                     {"label", s.objects[o].label},
                     {"count", count[o]},
                     {"min", {box[o][0], box[o][1], box[o][2]}},
                     {"max", {box[o][3], box[o][4], box[o][5]}}});
  }
  return {{"dims", s.dims}, {"spacing", s.spacing}, {"background", background}, {"grids", grids}};
}

int fail(const std::string& message) {
  std::fprintf(stderr, "mask_vdb_export: %s\n", message.c_str());
  return 1;
}

int run(const std::string& out_dir, const Labelled& s) {
  auto vdb = encode_object_masks(s.dims, s.object_of_voxel, s.objects, s.spacing);
  if (!vdb.ok()) return fail(vdb.error().message);
  PackWriter w;
  SectionShape m;
  m.element_type = pack::kElemBytes, m.rank = 3;
  for (size_t a = 0; a < 3; ++a) m.dims[a] = uint32_t(s.dims[a]), m.spacing[a] = s.spacing[a];
  std::vector<pack::ObjectParams> params(s.objects.size());
  for (size_t i = 0; i < params.size(); ++i) {
    std::memset(&params[i], 0, sizeof(params[i]));
    params[i].label = s.objects[i].label;
    std::snprintf(params[i].name, sizeof(params[i].name), "%s", s.objects[i].name.c_str());
  }
  SectionShape o;
  o.element_type = pack::kElemStruct, o.rank = 1, o.dims[0] = uint32_t(params.size());
  const std::string pack_path = out_dir + "/masks.limner";
  if (auto st = w.add(pack::kKindMask, 0, m, *vdb); !st.ok()) return fail(st.error().message);
  if (auto st = w.add(pack::kKindObjects, 0, o, std::as_bytes(std::span(params))); !st.ok())
    return fail(st.error().message);
  if (auto st = w.write_file(pack_path); !st.ok()) return fail(st.error().message);
  PackWriter unsegmented;  // the same objects without MASK, which export-masks must refuse
  if (auto st = unsegmented.add(pack::kKindObjects, 0, o, std::as_bytes(std::span(params))); !st.ok())
    return fail(st.error().message);
  if (auto st = unsegmented.write_file(out_dir + "/no_mask.limner"); !st.ok()) return fail(st.error().message);
  // What a user would do: take the section out of the pack file.
  auto pack = PackReader::open(pack_path);
  if (!pack.ok()) return fail(pack.error().message);
  const pack::SectionEntry* e = pack->find(pack::kKindMask);
  if (!e || !(pack->header().required_features & pack::kFeatureObjectMasks)) return fail("no 1.2 MASK in the pack");
  auto bytes = pack->read(*e, true);
  if (!bytes.ok()) return fail(bytes.error().message);
  std::ofstream(out_dir + "/masks.vdb", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes->data()), std::streamsize(bytes->size()));
  const float background = 3 * std::max({s.spacing[0], s.spacing[1], s.spacing[2]});
  std::ofstream(out_dir + "/expected.json") << expected(s, background).dump(1) << "\n";
  std::printf("%s/masks.vdb: %zu bytes\n", out_dir.c_str(), bytes->size());
  return 0;
}

}  // namespace
}  // namespace limner

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) return limner::fail("usage: mask_vdb_export OUT_DIR [RECIPE]");
  if (argc == 2) return limner::run(argv[1], limner::synthetic());
  auto s = limner::from_recipe(argv[2]);
  if (!s.ok()) return limner::fail(s.error().message);
  return limner::run(argv[1], *s);
}

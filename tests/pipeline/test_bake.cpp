// End-to-end bakes of a small synthetic segmented volume: pack contents, rebake reuse,
// cubes_from, cancellation and the bake-time errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "limner/pack.h"
#include "limner/pack_views.h"
#include "limner/pipeline.h"
#include "limner/progress.h"
#include "limner/recipe.h"
#include "limner/volume.h"

namespace limner {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int64_t kX = 32, kY = 20, kZ = 20;

// Label 1 fills x < 16, label 2 fills x >= 16 except a 2-voxel border of background.
int32_t label_at(int64_t x, int64_t y, int64_t z) {
  if (y < 2 || z < 2 || y >= kY - 2 || z >= kZ - 2) return 0;
  return x < 16 ? 1 : 2;
}

class BakeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("limner_bake_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    Volume v;
    v.grid.dims = {kX, kY, kZ};
    v.grid.spacing = {1.0f, 1.0f, 2.0f};
    v.data.resize(size_t(kX * kY * kZ));
    LabelVolume l;
    l.grid = v.grid;
    l.labels.resize(v.data.size());
    std::mt19937 rng(3);
    for (int64_t z = 0; z < kZ; ++z)
      for (int64_t y = 0; y < kY; ++y)
        for (int64_t x = 0; x < kX; ++x) {
          const size_t i = size_t(v.grid.index(x, y, z));
          l.labels[i] = label_at(x, y, z);
          const float base = l.labels[i] == 1 ? 80.f : l.labels[i] == 2 ? 170.f : 30.f;
          v.data[i] =
              std::round(base + 20.f * std::sin(0.7f * float(x)) * std::cos(0.5f * float(y + z)) + float(rng() % 15));
        }
    const Status sv = write_nifti((dir_ / "vol.nii.gz").string(), v);
    ASSERT_TRUE(sv.ok()) << sv.error().message;
    const Status sl = write_nifti_labels((dir_ / "lab.nii.gz").string(), l);
    ASSERT_TRUE(sl.ok()) << sl.error().message;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string example() { return std::string(LIMNER_SHARED_DATA) + "/textures/embark_unsplash_1.jpg"; }

  // Two objects; `b_extra` is spliced into object b.
  static std::string recipe_text(const std::string& a_extra = "", const std::string& b_extra = "") {
    return R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "settings": {"seed": 5, "colours": 2},
      "objects": [
        {"name": "a", "label": 1, "cube_size": 4, "render_scale": 2, "ambient": 0.2, "diffuse": 0.8,
         "silhouette": {"colour": [0.1, 0.2, 0.3], "strength": 0.6},
         "example": {"image": ")" +
           example() + R"(", "crop": [0, 0, 48, 48]})" + a_extra + R"(},
        {"name": "b", "label": 2, "cube_size": 4, "render_scale": 3, "opacity": 0.5, "visible": false)" +
           b_extra + R"(}
      ]})";
  }
  static Recipe recipe(const std::string& text) {
    auto r = parse_recipe(text, dir_.string());
    EXPECT_TRUE(r.ok()) << r.error().message;
    return r.ok() ? *r : Recipe{};
  }
  static Result<BakeReport> run(const Recipe& r, const std::string& out, bool force = false,
                                const std::atomic<bool>* cancel = nullptr, const std::string& reuse = "") {
    BakeOptions o;
    o.out = (dir_ / out).string();
    o.force = force;
    o.quiet = true;
    o.threads = 2;
    o.cancel = cancel;
    o.reuse = reuse;
    return bake(r, o);
  }
  static std::string path(const std::string& f) { return (dir_ / f).string(); }

  static json meta_of(const PackReader& p) {
    auto d = p.read(*p.find(pack::kKindMeta));
    EXPECT_TRUE(d.ok());
    return json::parse(std::string(reinterpret_cast<const char*>(d->data()), d->size()));
  }
  static std::vector<MaskObject> mask_objects(const std::vector<pack::ObjectParams>& objs) {
    std::vector<MaskObject> out;
    for (const pack::ObjectParams& o : objs) out.push_back({o.name, o.label});
    return out;
  }
  static std::vector<pack::ObjectParams> objects_of(const PackReader& p) {
    auto d = p.read(*p.find(pack::kKindObjects));
    std::vector<pack::ObjectParams> out(d->size() / sizeof(pack::ObjectParams));
    std::memcpy(out.data(), d->data(), out.size() * sizeof(pack::ObjectParams));
    return out;
  }
  // The RGBA texels of one set's 16 cubes, cube after cube.
  static std::vector<uint8_t> set_texels(const PackReader& p, uint32_t set, uint32_t cube_size) {
    const pack::SectionEntry* e = p.find(pack::kKindAtlas);
    auto d = p.read(*e);
    const uint8_t* a = reinterpret_cast<const uint8_t*>(d->data());
    const uint32_t S = e->params[pack::kAtlasSlotSize], G = e->params[pack::kAtlasGutter];
    std::vector<uint8_t> out;
    for (uint32_t c = 0; c < 16; ++c) {
      auto slot = pack::atlas_slot(set, c, S, 1);
      slot.x += G, slot.y += G, slot.z += G;  // the cube inside its gutter
      for (uint32_t z = 0; z < cube_size; ++z)
        for (uint32_t y = 0; y < cube_size; ++y)
          for (uint32_t x = 0; x < cube_size; ++x) {
            const size_t i = ((size_t(slot.z + z) * e->dims[1] + slot.y + y) * e->dims[0] + slot.x + x) * 4;
            out.insert(out.end(), a + i, a + i + 4);
          }
    }
    return out;
  }

  static fs::path dir_;
};
fs::path BakeTest::dir_;

TEST_F(BakeTest, TwoObjectPackMatchesTheRecipe) {
  auto rep = run(recipe(recipe_text()), "two.limner");
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  auto p = PackReader::open(path("two.limner"));
  ASSERT_TRUE(p.ok()) << p.error().message;
  ASSERT_TRUE(p->validate().ok()) << p->validate().error().message;

  const auto objs = objects_of(*p);
  ASSERT_EQ(objs.size(), 2u);
  EXPECT_STREQ(objs[0].name, "a");
  EXPECT_STREQ(objs[1].name, "b");
  EXPECT_EQ(objs[0].label, 1u);
  EXPECT_EQ(objs[1].label, 2u);
  EXPECT_FLOAT_EQ(objs[0].render_scale, 2.f);
  EXPECT_FLOAT_EQ(objs[0].ambient, 0.2f);
  EXPECT_FLOAT_EQ(objs[0].diffuse, 0.8f);
  EXPECT_FLOAT_EQ(objs[0].silhouette_rgb[2], 0.3f);
  EXPECT_FLOAT_EQ(objs[0].silhouette_strength, 0.6f);
  EXPECT_FLOAT_EQ(objs[1].opacity, 0.5f);
  EXPECT_TRUE(objs[0].flags & pack::kObjectVisible);
  EXPECT_FALSE(objs[1].flags & pack::kObjectVisible);
  EXPECT_EQ(objs[1].cube_size, 4u);
  EXPECT_EQ(objs[1].atlas_set, 1u);
  EXPECT_NE(objs[0].input_hash, objs[1].input_hash);

  // Mask: read back through OpenVDB, one object label per voxel.
  const pack::SectionEntry* m = p->find(pack::kKindMask);
  ASSERT_NE(m, nullptr);
  auto mb = p->read(*m);
  EXPECT_TRUE(p->header().required_features & pack::kFeatureObjectMasks);
  auto mask = decode_object_masks(mb->bytes(), {kX, kY, kZ}, mask_objects(objs));
  ASSERT_TRUE(mask.ok()) << mask.error().message;
  for (int64_t z = 0; z < kZ; ++z)
    for (int64_t y = 0; y < kY; ++y)
      for (int64_t x = 0; x < kX; ++x) ASSERT_EQ((*mask)[size_t((z * kY + y) * kX + x)], label_at(x, y, z));

  // Volume stored as u8 (it fits), tiling over the smallest render scale, atlas of two sets.
  const pack::SectionEntry* v = p->find(pack::kKindVolume);
  EXPECT_EQ(v->element_type, pack::kElemU8);
  EXPECT_FLOAT_EQ(v->spacing[2], 2.f);
  // The tiling is oblique and metric (SPEC.md "Texture lookup"): T_i = ceil(sum_j |R_ij| A_j X_j /
  // r_min) + 1 for X = (32, 20, 20), A = (1, 1, 2) / cbrt 2, r_min = 2: rows of 32.87, 42.00 and
  // 36.97 lookup units, so 18, 22 and 20 cells (the voxel lookup had 18, 19 and 22).
  const pack::SectionEntry* t = p->find(pack::kKindTiling);
  EXPECT_EQ(t->params[pack::kTilingOrientation], uint32_t(pack::kTilingOblique));
  EXPECT_EQ(t->params[pack::kTilingSpace], uint32_t(pack::kTilingMetricSpace));
  EXPECT_TRUE(p->header().required_features & pack::kFeatureObliqueTiling);
  EXPECT_TRUE(p->header().required_features & pack::kFeatureMetricLookup);
  EXPECT_EQ(t->dims[0], 18u);
  EXPECT_EQ(t->dims[1], 22u);
  EXPECT_EQ(t->dims[2], 20u);
  const pack::SectionEntry* a = p->find(pack::kKindAtlas);
  EXPECT_EQ(a->params[pack::kAtlasSlotSize], 6u);  // 4^3 cubes with a 1-texel gutter
  EXPECT_EQ(a->params[pack::kAtlasGutter], 1u);
  EXPECT_EQ(a->params[pack::kAtlasSetCount], 2u);
  EXPECT_EQ(a->dims[2], 12u);
  // Colour transfer gave object a colour; object b keeps its greys.
  const auto ta = set_texels(*p, 0, 4), tb = set_texels(*p, 1, 4);
  bool a_coloured = false, b_grey = true;
  for (size_t i = 0; i < ta.size(); i += 4) a_coloured = a_coloured || ta[i] != ta[i + 1] || ta[i + 1] != ta[i + 2];
  for (size_t i = 0; i < tb.size(); i += 4) b_grey = b_grey && tb[i] == tb[i + 1] && tb[i + 1] == tb[i + 2];
  EXPECT_TRUE(a_coloured);
  EXPECT_TRUE(b_grey);

  const json meta = meta_of(*p);
  EXPECT_EQ(meta["objects"][0]["source"], "baked");
  EXPECT_EQ(meta["objects"].size(), 2u);
  EXPECT_FALSE(meta["inputs"].empty());
  EXPECT_EQ(meta["tool"], "limner-bake");
}

// A CT's Hounsfield units: integers, negative, spanning more than a byte. SVOL keeps them exactly
// as u16 plus an offset (feature bit 5), compressed with the recipe's codec, and the GPU-ready
// sections computed from it validate.
TEST_F(BakeTest, SignedIntegerScanIsStoredAsU16WithAnOffset) {
  auto vol = read_volume((dir_ / "vol.nii.gz").string());
  ASSERT_TRUE(vol.ok()) << vol.error().message;
  for (float& v : vol->data) v = 4 * v - 1024;
  ASSERT_TRUE(write_nifti((dir_ / "hu.nii.gz").string(), *vol).ok());
  const std::string text = R"({"volume": "hu.nii.gz", "labels": "lab.nii.gz",
      "settings": {"seed": 5, "colours": 2, "compression": "zstd"},
      "objects": [{"name": "a", "label": 1, "cube_size": 4}]})";
  ASSERT_TRUE(run(recipe(text), "hu.limner").ok());
  auto p = PackReader::open(path("hu.limner"));
  ASSERT_TRUE(p.ok()) << p.error().message;
  ASSERT_TRUE(p->validate().ok());
  const pack::SectionEntry* e = p->find(pack::kKindVolume);
  const float lo = *std::min_element(vol->data.begin(), vol->data.end());
  ASSERT_LT(lo, 0.f);
  EXPECT_EQ(e->element_type, pack::kElemU16);
  EXPECT_EQ(pack::volume_value_offset(e->params), int32_t(lo));
  EXPECT_EQ(e->codec, pack::kCodecZstd);
  EXPECT_TRUE(p->header().required_features & pack::kFeatureVolumeOffset);
  auto v = read_volume(*p);
  ASSERT_TRUE(v.ok()) << v.error().message;
  const auto stored = v->values<uint16_t>();
  ASSERT_EQ(stored.size(), vol->data.size());
  for (size_t i = 0; i < stored.size(); ++i)
    ASSERT_EQ(float(int32_t(stored[i]) + v->value_offset), vol->data[i]) << "voxel " << i;
}

TEST_F(BakeTest, SameSeedSamePackWhateverTheThreads) {
  const Recipe r = recipe(recipe_text());
  BakeOptions o;
  o.quiet = true;
  o.out = path("one_thread.limner");
  o.threads = 1;
  ASSERT_TRUE(bake(r, o).ok());
  o.out = path("two_threads.limner");
  o.threads = 2;
  ASSERT_TRUE(bake(r, o).ok());
  auto a = PackReader::open(path("one_thread.limner")), b = PackReader::open(path("two_threads.limner"));
  for (uint32_t kind : {pack::kKindAtlas, pack::kKindTiling, pack::kKindObjects, pack::kKindOpacity}) {
    auto da = a->read(*a->find(kind)), db = b->read(*b->find(kind));
    ASSERT_EQ(da->size(), db->size()) << fourcc_string(kind);
    EXPECT_EQ(std::memcmp(da->data(), db->data(), da->size()), 0) << fourcc_string(kind);
  }
  // A VDB stream carries a fresh archive UUID, so the mask is compared decoded.
  auto ma = a->read(*a->find(pack::kKindMask)), mb = b->read(*b->find(pack::kKindMask));
  const auto objects = mask_objects(objects_of(*a));
  auto da = decode_object_masks(ma->bytes(), {kX, kY, kZ}, objects);
  auto db = decode_object_masks(mb->bytes(), {kX, kY, kZ}, objects);
  ASSERT_TRUE(da.ok() && db.ok());
  EXPECT_EQ(*da, *db);
}

// The colour count and the opacity-table size are the recipe's, in every section that carries them.
TEST_F(BakeTest, ColoursAndOpacityEntriesComeFromTheRecipe) {
  std::string text = recipe_text();
  const std::string settings = R"("seed": 5, "colours": 2)";
  text.replace(text.find(settings), settings.size(), R"("seed": 5, "colours": 3, "opacity_entries": 40)");
  auto rep = run(recipe(text), "k3.limner");
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  auto p = PackReader::open(path("k3.limner"));
  ASSERT_TRUE(p.ok()) << p.error().message;
  ASSERT_TRUE(p->validate().ok()) << p->validate().error().message;
  const pack::SectionEntry* a = p->find(pack::kKindAtlas);
  EXPECT_EQ(a->params[pack::kAtlasColours], 3u);
  EXPECT_EQ(a->params[pack::kAtlasLayersPerSet], pack::atlas_layers(3));
  EXPECT_EQ(a->dims[2], 2 * pack::atlas_layers(3) * 6);  // two sets of slot 6
  EXPECT_EQ(p->find(pack::kKindTiling)->params[pack::kTilingColours], 3u);
  const pack::SectionEntry* o = p->find(pack::kKindOpacity);
  EXPECT_EQ(o->dims[0], 40u);
  EXPECT_EQ(o->dims[1], 2u);
  // The ramp still spans [0, opacity]: object b (opacity 0.5) reaches 0.5 at the top entry.
  auto d = p->read(*o);
  ASSERT_TRUE(d.ok());
  std::vector<float> tf(d->size() / sizeof(float));
  std::memcpy(tf.data(), d->data(), d->size());
  EXPECT_NEAR(tf[40 + 39], 0.5f, 1e-4f);
  EXPECT_NEAR(tf[40], 0.0f, 1e-4f);
}

TEST_F(BakeTest, RefusesToOverwriteWithoutForce) {
  std::ofstream(path("taken.limner")) << "precious";
  auto rep = run(recipe(recipe_text()), "taken.limner");
  ASSERT_FALSE(rep.ok());
  EXPECT_NE(rep.error().message.find("--force"), std::string::npos);
  std::ifstream in(path("taken.limner"));
  std::string s;
  in >> s;
  EXPECT_EQ(s, "precious");
}

TEST_F(BakeTest, RebakeReusesUnchangedObjects) {
  ASSERT_TRUE(run(recipe(recipe_text()), "iter.limner").ok());
  auto first = PackReader::open(path("iter.limner"));
  const auto a_before = set_texels(*first, 0, 4);
  // b's cube size changes (rebake); a's lighting changes (render parameter only: reuse).
  const std::string changed = recipe_text(R"(, "ambient": 0.5)", R"(, "cube_size": 5)");
  auto rep = run(recipe(changed), "iter.limner", true);
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  EXPECT_EQ(rep->objects[0].source, "reused");
  EXPECT_EQ(rep->objects[1].source, "baked");
  auto second = PackReader::open(path("iter.limner"));
  ASSERT_TRUE(second.ok());
  ASSERT_TRUE(second->validate().ok());
  const json meta = meta_of(*second);
  EXPECT_EQ(meta["objects"][0]["source"], "reused");
  EXPECT_EQ(meta["objects"][0]["reused"], true);
  EXPECT_EQ(meta["objects"][1]["source"], "baked");
  EXPECT_EQ(meta["objects"][1]["reused"], false);
  EXPECT_EQ(objects_of(*second)[0].ambient, 0.5f);
  EXPECT_EQ(objects_of(*second)[1].cube_size, 5u);
  EXPECT_EQ(set_texels(*second, 0, 4), a_before);  // slot grew to 5, the cubes did not change
  // Same recipe again: everything reused.
  auto again = run(recipe(changed), "iter.limner", true);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->objects[1].source, "reused");
}

// Without a recipe render_scale, a solid's texel is a quarter voxel and a scan sample's half a
// voxel; a rebake that reuses the solid's cubes keeps its scale.
TEST_F(BakeTest, DefaultRenderScaleFollowsTheTextureSource) {
  const std::string text = R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "settings": {"seed": 5, "colours": 2},
      "objects": [
        {"name": "solid", "label": 1, "cube_size": 8, "sample": "example",
         "example": {"image": ")" +
                           example() + R"(", "crop": [0, 0, 120, 120]}},
        {"name": "scan", "label": 2, "cube_size": 8}]})";
  auto rep = run(recipe(text), "scales.limner");
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  EXPECT_EQ(rep->objects[0].texture_source, "example");
  EXPECT_EQ(rep->objects[1].texture_source, "scan");
  auto p = PackReader::open(path("scales.limner"));
  ASSERT_TRUE(p.ok());
  EXPECT_FLOAT_EQ(objects_of(*p)[0].render_scale, 2.f);
  EXPECT_FLOAT_EQ(objects_of(*p)[1].render_scale, 4.f);
  // One working example pixel per texel: 2 lookup units (the voxels' mean edge, cbrt 2 mm) over 8 texels.
  const json meta = meta_of(*p);
  EXPECT_NEAR(
      meta["objects"][0]["example_pixel_mm"].get<double>() * meta["objects"][0]["example_working_factor"].get<double>(),
      2.0 * std::cbrt(2.0) / 8.0, 1e-6);

  auto again = run(recipe(text), "scales.limner", true);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->objects[0].source, "reused");
  auto q = PackReader::open(path("scales.limner"));
  EXPECT_FLOAT_EQ(objects_of(*q)[0].render_scale, 2.f);
  EXPECT_FLOAT_EQ(objects_of(*q)[1].render_scale, 4.f);
  EXPECT_EQ(meta_of(*q)["objects"][0]["texture_source"], "example");  // a reused object's source stays in META

  // A solid baked at a recipe's own scale, then reused once the recipe leaves the scale to the
  // bake: the cubes are the same, the scale becomes the solids' default, not the scan's.
  const std::string unscaled_solid = R"("cube_size": 8, "sample": "example")";
  std::string scaled = text;
  scaled.replace(scaled.find(unscaled_solid), unscaled_solid.size(),
                 R"("cube_size": 8, "render_scale": 4, "sample": "example")");
  ASSERT_TRUE(run(recipe(scaled), "rescaled.limner").ok());
  auto r1 = PackReader::open(path("rescaled.limner"));
  EXPECT_FLOAT_EQ(objects_of(*r1)[0].render_scale, 4.f);
  auto unscaled = run(recipe(text), "rescaled.limner", true);
  ASSERT_TRUE(unscaled.ok()) << unscaled.error().message;
  EXPECT_EQ(unscaled->objects[0].source, "reused");
  auto r2 = PackReader::open(path("rescaled.limner"));
  EXPECT_FLOAT_EQ(objects_of(*r2)[0].render_scale, 2.f);
}

TEST_F(BakeTest, ObjectsSharingAnExampleGetTheirOwnSolids) {
  // Objects with one example share its preparation; each object's cubes must still be those it
  // gets when baked alone, and differ from the other's (seeds by name).
  const std::string solid =
      R"("cube_size": 8, "sample": "example", "example": {"image": ")" + example() + R"(", "crop": [0, 0, 120, 120]}})";
  const std::string both = R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "settings": {"seed": 5, "colours": 2},
      "objects": [{"name": "a", "label": 1, )" +
                           solid + R"(, {"name": "b", "label": 2, )" + solid + "]}";
  const std::string alone = R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "settings": {"seed": 5, "colours": 2},
      "objects": [{"name": "b", "label": 2, )" +
                            solid + "]}";
  ASSERT_TRUE(run(recipe(both), "shared_both.limner").ok());
  ASSERT_TRUE(run(recipe(alone), "shared_alone.limner").ok());
  auto p = PackReader::open(path("shared_both.limner")), q = PackReader::open(path("shared_alone.limner"));
  ASSERT_TRUE(p.ok() && q.ok());
  EXPECT_EQ(set_texels(*p, 1, 8), set_texels(*q, 0, 8));
  EXPECT_NE(set_texels(*p, 0, 8), set_texels(*p, 1, 8));
  // The example alone made these textures: no sample box was searched, and META names none.
  const json meta = meta_of(*p);
  for (const json& o : meta["objects"]) {
    EXPECT_EQ(o["texture_source"], "example");
    EXPECT_FALSE(o.contains("sample")) << o.dump();
  }
}

TEST_F(BakeTest, CubesFromCarriesExactlyThoseCubes) {
  ASSERT_TRUE(run(recipe(recipe_text()), "library.limner").ok());
  auto lib = PackReader::open(path("library.limner"));
  const auto b_cubes = set_texels(*lib, 1, 4);
  const std::string text = R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "settings": {"colours": 2},
      "objects": [{"name": "left", "label": 1, "cubes_from": "library.limner#b"},
                  {"name": "right", "label": 2, "cube_size": 4}]})";
  auto rep = run(recipe(text), "borrow.limner");
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  EXPECT_EQ(rep->objects[0].source, "cubes_from");
  auto p = PackReader::open(path("borrow.limner"));
  ASSERT_TRUE(p->validate().ok());
  EXPECT_EQ(set_texels(*p, 0, 4), b_cubes);
  EXPECT_EQ(objects_of(*p)[0].texture_source, 1u);
  EXPECT_EQ(meta_of(*p)["objects"][0]["cubes_from"], path("library.limner") + "#b");

  const std::string missing = R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz",
      "objects": [{"name": "left", "label": 1, "cubes_from": "library.limner#liver"}]})";
  auto bad = run(recipe(missing), "borrow2.limner");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("has no object \"liver\""), std::string::npos) << bad.error().message;
  EXPECT_FALSE(fs::exists(path("borrow2.limner")));
}

TEST_F(BakeTest, InterruptedBakeLeavesNoPack) {
  std::atomic<bool> cancel{true};
  auto rep = run(recipe(recipe_text()), "cancelled.limner", false, &cancel);
  ASSERT_FALSE(rep.ok());
  EXPECT_EQ(rep.error().code, Errc::cancelled);
  EXPECT_FALSE(fs::exists(path("cancelled.limner")));
  // An interrupted rebake keeps the previous pack as it was, and leaves no temporaries.
  ASSERT_TRUE(run(recipe(recipe_text()), "keep.limner").ok());
  const auto before = hash_file(path("keep.limner"));
  auto again = run(recipe(recipe_text("", R"(, "cube_size": 5)")), "keep.limner", true, &cancel);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(*hash_file(path("keep.limner")), *before);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(BakeTest, UnsegmentedRecipeUsesValueRanges) {
  const std::string text = R"({"volume": "vol.nii.gz", "settings": {"compression": "none"},
      "objects": [{"name": "dark", "value_range": [50, 125], "cube_size": 4},
                  {"name": "bright", "value_range": [140, 230], "cube_size": 4, "opacity": 0.7}]})";
  auto rep = run(recipe(text), "unsegmented.limner");
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  auto p = PackReader::open(path("unsegmented.limner"));
  ASSERT_TRUE(p.ok());
  ASSERT_TRUE(p->validate().ok()) << p->validate().error().message;
  EXPECT_EQ(p->find(pack::kKindMask), nullptr);  // no labels: objects are value ranges
  const auto objs = objects_of(*p);
  ASSERT_EQ(objs.size(), 2u);
  EXPECT_TRUE(objs[1].flags & pack::kObjectByValueRange);
  EXPECT_FLOAT_EQ(objs[1].value_min, 140.f);
  EXPECT_FLOAT_EQ(objs[1].value_max, 230.f);
  // The opacity ramp of "bright" is 0 below its range and reaches its opacity inside it.
  const pack::SectionEntry* t = p->find(pack::kKindOpacity);
  auto tf = p->read(*t);
  const auto f = tf->as<float>();
  const float lo = t->value_range[0], hi = t->value_range[1];
  auto entry = [&](float v) { return f[256 + size_t(std::lround((v - lo) / (hi - lo) * 255.f))]; };
  EXPECT_FLOAT_EQ(entry(lo), 0.f);
  EXPECT_NEAR(entry(185.f), 0.7f, 1e-5);
}

// An RGB sample volume with labels: the region is one byte per voxel (not per float), so the
// search reads only inside its arrays (the ASan build runs this too) and stays in label 1.
TEST_F(BakeTest, RgbSampleWithLabelsSearchesInsideTheLabel) {
  Volume rgb;
  rgb.grid.dims = {kX, kY, kZ};
  rgb.grid.spacing = {1.0f, 1.0f, 2.0f};
  rgb.channels = 3;
  rgb.data.resize(size_t(kX * kY * kZ) * 3);
  for (int64_t z = 0; z < kZ; ++z)
    for (int64_t y = 0; y < kY; ++y)
      for (int64_t x = 0; x < kX; ++x) {
        float* p = &rgb.data[size_t(rgb.grid.index(x, y, z)) * 3];
        const float t = 0.5f + 0.4f * std::sin(0.9f * float(x + 2 * y + 3 * z));
        p[0] = x < 16 ? t : 0.1f, p[1] = 0.3f, p[2] = x < 16 ? 1.0f - t : 0.9f;
      }
  ASSERT_TRUE(write_nifti(path("rgb.nii.gz"), rgb).ok());
  const std::string text = R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "objects": [
      {"name": "a", "label": 1, "cube_size": 4, "sample": {"volume": "rgb.nii.gz", "labels": "lab.nii.gz"}},
      {"name": "b", "label": 2, "cube_size": 4, "sample": {"volume": "rgb.nii.gz", "labels": "lab.nii.gz", "label": 1}}]})";
  auto rep = run(recipe(text), "rgb.limner");
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  for (const ObjectReport& o : rep->objects) {
    EXPECT_EQ(o.sample_pass, 1) << o.name;
    EXPECT_GE(o.sample_inside, 0.9) << o.name;
    // Label 1 is x < 16, y and z in [2, 18): the box keeps to it but for the cell rounding.
    EXPECT_LE(o.sample.origin[0] + o.sample.size[0], 16) << o.name;
    for (size_t a = 0; a < 3; ++a) EXPECT_GE(o.sample.size[a], 8) << o.name;
  }
  auto p = PackReader::open(path("rgb.limner"));
  ASSERT_TRUE(p.ok());
  const auto texels = set_texels(*p, 0, 4);
  bool coloured = false;
  for (size_t i = 0; i < texels.size(); i += 4) coloured = coloured || texels[i] != texels[i + 2];
  EXPECT_TRUE(coloured);  // the sample's own colours, no transfer
}

TEST_F(BakeTest, AbsentLabelsAndTooSmallVolumesAreNamed) {
  const std::string absent = R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz",
      "objects": [{"name": "a", "label": 1, "cube_size": 4}, {"name": "ghost", "labels": [7, 2]}]})";
  auto r1 = run(recipe(absent), "absent.limner");
  ASSERT_FALSE(r1.ok());
  EXPECT_NE(r1.error().message.find("objects[1] (ghost): label 7 is absent from"), std::string::npos)
      << r1.error().message;
  // Region 1's largest inscribed box is 16^3, but auto searches the whole 32x20x20 volume: a
  // cube size of 10 (20 per sample side) bakes, 11 cannot fit two cubes along y or z.
  auto fits = run(recipe(R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz",
      "objects": [{"name": "a", "label": 1, "cube_size": 10}]})"),
                  "fits.limner");
  ASSERT_TRUE(fits.ok()) << fits.error().message;
  EXPECT_EQ(fits->objects[0].sample.size[1], 20);
  const std::string small = R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz",
      "objects": [{"name": "a", "label": 1, "cube_size": 11}]})";
  auto r2 = run(recipe(small), "small.limner");
  ASSERT_FALSE(r2.ok());
  EXPECT_EQ(r2.error().message,
            "objects[0] (a): the sample volume vol.nii.gz is 32x20x20 voxels, smaller than two cubes (22 voxels) "
            "along y; lower cube_size to at most 10 or give a larger sample volume");
  EXPECT_FALSE(fs::exists(path("small.limner")));
}

}  // namespace
}  // namespace limner

namespace limner {
namespace {

// The bar's line: the share done, and from 2% the time left at the rate so far.
TEST(Progress, TheLineShowsTheShareDoneAndTheTimeLeft) {
  const std::string quarter = progress_line("cubes", 0.25, 30.0);  // 30 s for a quarter: 90 s left
  EXPECT_EQ(quarter.rfind("cubes [#######.......................]  25.0%", 0), 0u) << quarter;
  EXPECT_NE(quarter.find("1:30 left"), std::string::npos) << quarter;
  EXPECT_EQ(progress_line("cubes", 0.01, 5.0).find("left"), std::string::npos);  // too early to tell
  const std::string done = progress_line("cubes", 1.0, 120.0);
  EXPECT_NE(done.find("100.0%"), std::string::npos) << done;
  EXPECT_EQ(done.find("left"), std::string::npos) << done;
}

}  // namespace
}  // namespace limner

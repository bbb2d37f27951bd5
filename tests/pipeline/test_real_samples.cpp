// `sample: auto` at the default cube size 16 on real data that the inscribed-box search refused:
// thin cortical regions of an atlas (Colin27 + AAL, Debian mricron-data) and the value-range
// objects of the unsegmented engine CT (../shared/data, skipped when absent).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "limner/pipeline.h"
#include "limner/recipe.h"
#include "limner/volume.h"

namespace limner {
namespace {

namespace fs = std::filesystem;

fs::path temp_pack(const std::string& name) {
  return fs::temp_directory_path() / ("limner_real_" + std::to_string(::getpid()) + "_" + name + ".limner");
}

Result<BakeReport> bake_quietly(const Recipe& r, const fs::path& out) {
  BakeOptions o;
  o.out = out.string();
  o.quiet = true;
  o.threads = 2;
  auto rep = bake(r, o);
  fs::remove(out);
  return rep;
}

void expect_sample_of_two_cubes(const ObjectReport& o, std::array<int64_t, 3> dims) {
  EXPECT_EQ(o.source, "baked") << o.name;
  for (size_t a = 0; a < 3; ++a) {
    EXPECT_GE(o.sample.size[a], 32) << o.name;
    EXPECT_LE(o.sample.origin[a] + o.sample.size[a], dims[a]) << o.name;
  }
}

TEST(RealSamples, EveryCorticalRegionBakesAtCubeSize16) {
  const std::string dir = std::string(LIMNER_SOURCE_DIR) + "/tests/pipeline";
  std::ifstream in(dir + "/cortex16.json");
  std::stringstream text;
  text << in.rdbuf();
  auto doc = nlohmann::json::parse(text.str());
  const std::string example = std::string(LIMNER_SHARED_DATA) + "/textures/embark_unsplash_1.jpg";
  if (fs::exists(example)) doc["objects"][0]["example"] = example;  // one object matched to a photo
  auto recipe = parse_recipe(doc.dump(), dir);
  ASSERT_TRUE(recipe.ok()) << recipe.error().message << " (scripts/setup installs mricron-data)";
  auto labels = read_labels(recipe->labels);
  ASSERT_TRUE(labels.ok()) << labels.error().message;
  const auto dims = labels->grid.dims;

  // The previous search (a box inside the region) finds nothing of 32 voxels per side.
  for (const ObjectSpec& o : recipe->objects) {
    const std::set<int32_t> mine(o.labels.begin(), o.labels.end());
    std::vector<uint8_t> region(labels->labels.size());
    for (size_t v = 0; v < region.size(); ++v) region[v] = mine.count(labels->labels[v]) != 0;
    EXPECT_EQ(largest_box(MaskView{dims, region}, {32, 32, 32}).voxel_count(), 0) << o.name;
  }
  auto rep = bake_quietly(*recipe, temp_pack("cortex"));
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  ASSERT_EQ(rep->objects.size(), 5u);
  std::set<std::array<int64_t, 3>> origins;
  for (const ObjectReport& o : rep->objects) {
    expect_sample_of_two_cubes(o, dims);
    EXPECT_EQ(o.sample_pass, 2) << o.name;       // the whole dataset was searched
    EXPECT_GE(o.sample_inside, 0.05) << o.name;  // ... and the box still holds the object's tissue
    origins.insert(o.sample.origin);
  }
  EXPECT_EQ(origins.size(), 5u);  // each region found its own box
}

TEST(RealSamples, EveryValueRangeObjectOfTheEngineBakesAtCubeSize16) {
  const std::string engine = std::string(LIMNER_SHARED_DATA) + "/volumes/engine_ct_256x256x128_u8.nii.gz";
  if (!fs::exists(engine)) GTEST_SKIP() << engine << " is absent";
  const std::string text = R"({"volume": ")" + engine + R"(", "objects": [
      {"name": "block", "value_range": [60, 159]}, {"name": "metal", "value_range": [160, 255]}]})";
  auto recipe = parse_recipe(text, ".");
  ASSERT_TRUE(recipe.ok()) << recipe.error().message;
  auto volume = read_volume(engine);
  ASSERT_TRUE(volume.ok());
  for (const ObjectSpec& o : recipe->objects) {
    std::vector<uint8_t> region(volume->data.size());
    for (size_t v = 0; v < region.size(); ++v)
      region[v] = volume->data[v] >= o.value_lo && volume->data[v] <= o.value_hi;
    EXPECT_EQ(largest_box(MaskView{volume->grid.dims, region}, {32, 32, 32}).voxel_count(), 0) << o.name;
  }
  auto rep = bake_quietly(*recipe, temp_pack("engine"));
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  for (const ObjectReport& o : rep->objects) {
    expect_sample_of_two_cubes(o, volume->grid.dims);
    EXPECT_GE(o.sample_inside, 0.3) << o.name;
  }
}

}  // namespace
}  // namespace limner

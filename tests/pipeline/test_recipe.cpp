// Recipe validation: one test per kind of bad field, each checking the JSON path in the message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "limner/recipe.h"

namespace limner {
namespace {

namespace fs = std::filesystem;

class RecipeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("limner_recipe_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    for (const char* f : {"vol.nii.gz", "lab.nii.gz", "ex.png", "tex.limner"}) std::ofstream(dir_ / f) << "x";
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A valid recipe with one replacement applied to its objects[1].
  std::string with_object(const std::string& second) const {
    return R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz",
               "objects": [{"name": "a", "label": 1, "example": "ex.png"}, )" +
           second + "]}";
  }
  Result<Recipe> parse(const std::string& text) const { return parse_recipe(text, dir_.string(), "r.json"); }
  // Parses and expects failure whose message has `needle`.
  void expect_error(const std::string& text, const std::string& needle) const {
    auto r = parse(text);
    ASSERT_FALSE(r.ok()) << "expected an error containing: " << needle;
    EXPECT_EQ(r.error().code, Errc::bad_input);
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  }
  fs::path dir_;
};

TEST_F(RecipeTest, ValidRecipeParsesWithDefaultsAndAbsolutePaths) {
  auto r = parse(with_object(R"({"name": "b", "labels": [2, 3], "cube_size": 8, "render_scale": 2,
      "sample": {"box": [0, 0, 0, 16, 16, 16]}, "silhouette": {"colour": [1, 0, 0], "strength": 0.5},
      "opacity": 0.4, "visible": false})"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->objects.size(), 2u);
  EXPECT_EQ(r->volume, (dir_ / "vol.nii.gz").string());
  EXPECT_EQ(r->objects[0].example->image, (dir_ / "ex.png").string());
  EXPECT_EQ(r->objects[0].cube_size, 16);
  const ObjectSpec& b = r->objects[1];
  EXPECT_EQ(b.labels, (std::vector<int32_t>{2, 3}));
  EXPECT_EQ(b.cube_size, 8);
  EXPECT_EQ(b.sample.kind, SampleSpec::Kind::box);
  EXPECT_EQ(b.sample.box.size[2], 16);
  EXPECT_FLOAT_EQ(b.silhouette_rgb[0], 1.f);
  EXPECT_FLOAT_EQ(b.silhouette_strength, 0.5f);
  EXPECT_FALSE(b.visible);
  EXPECT_EQ(r->settings.compression, pack::kCodecZstd);
}

TEST_F(RecipeTest, MissingFileNamesPathAndFile) {
  expect_error(with_object(R"({"name": "b", "label": 2, "example": "nope.png"})"),
               "objects[1].example: file not found: " + (dir_ / "nope.png").string());
  expect_error(R"({"volume": "missing.nii", "objects": [{"name": "a", "value_range": [0, 1]}]})",
               "volume: file not found");
}

TEST_F(RecipeTest, UnknownKeysAreTypos) {
  expect_error(with_object(R"({"name": "b", "label": 2, "cube_sise": 8})"), "objects[1].cube_sise: unknown key");
  expect_error(R"({"volume": "vol.nii.gz", "lables": "lab.nii.gz", "objects": [{"name": "a", "value_range": [0, 1]}]})",
               "lables: unknown key");
  expect_error(with_object(R"({"name": "b", "label": 2, "silhouette": {"colour": [0,0,0], "strenght": 1}})"),
               "objects[1].silhouette.strenght: unknown key");
}

TEST_F(RecipeTest, NumbersOutOfRangeOrWrongType) {
  expect_error(with_object(R"({"name": "b", "label": 2, "cube_size": 2})"), "objects[1].cube_size: must be in [4, 64]");
  expect_error(with_object(R"({"name": "b", "label": 2, "render_scale": "big"})"),
               "objects[1].render_scale: expected a number");
  expect_error(with_object(R"({"name": "b", "label": 2, "opacity": 1.5})"), "objects[1].opacity: must be in [0, 1]");
  expect_error(with_object(R"({"name": "b", "label": -2})"), "objects[1].label: must be in [1, ");
}

TEST_F(RecipeTest, ArraysOfTheWrongShape) {
  expect_error(with_object(R"({"name": "b", "label": 2, "silhouette": {"colour": [1, 0]}})"),
               "objects[1].silhouette.colour: expected [r, g, b]");
  expect_error(with_object(R"({"name": "b", "label": 2, "sample": {"box": [0, 0, 0, 8, 8]}})"),
               "objects[1].sample.box: expected an array of 6 integers");
  expect_error(with_object(R"({"name": "b", "label": 2, "example": {"image": "ex.png", "crop": [0, 0, 0, 5]}})"),
               "objects[1].example.crop: size must be positive");
}

TEST_F(RecipeTest, ObjectDefinitionConflicts) {
  expect_error(with_object(R"({"name": "b", "label": 2, "value_range": [0, 1]})"),
               "objects[1]: give exactly one of \"label\", \"labels\" and \"value_range\"");
  expect_error(with_object(R"({"name": "a", "label": 2})"), "objects[1].name: \"a\" is used by an earlier object");
  expect_error(with_object(R"({"name": "b", "labels": [1]})"), "objects[1]: label 1 belongs to an earlier object");
  expect_error(with_object(R"({"label": 2})"), "objects[1].name: missing");
}

TEST_F(RecipeTest, CubesFromNeedsPackAndName) {
  expect_error(with_object(R"({"name": "b", "label": 2, "cubes_from": "tex.limner"})"),
               "objects[1].cubes_from: expected \"PACK.limner#object\"");
  expect_error(with_object(R"({"name": "b", "label": 2, "cubes_from": "gone.limner#liver"})"),
               "objects[1].cubes_from: file not found");
  expect_error(with_object(R"({"name": "b", "label": 2, "cubes_from": "tex.limner#liver", "example": "ex.png"})"),
               "objects[1].example: conflicts with \"cubes_from\"");
  auto ok = parse(with_object(R"({"name": "b", "label": 2, "cubes_from": "tex.limner#liver"})"));
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok->objects[1].cubes_from_name, "liver");
}

TEST_F(RecipeTest, SettingsEnumsAndSampleKinds) {
  const std::string objs = R"("objects": [{"name": "a", "label": 1}])";
  expect_error(R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "settings": {"edges": "smooth"}, )" + objs + "}",
               "settings.edges: expected \"volumes\", \"factor\" or \"none\"");
  expect_error(R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "settings": {"compression": "lz4"}, )" + objs + "}",
               "settings.compression: expected \"none\" or \"zstd\"");
  expect_error(R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "settings": {"threshold": 0}, )" + objs + "}",
               "settings.threshold: must be in (0, 1)");
  expect_error(with_object(R"({"name": "b", "label": 2, "sample": "largest"})"),
               "objects[1].sample: expected \"auto\"");
  expect_error(R"({"volume": "vol.nii.gz", "objects": [{"name": "a", "label": 1}]})",
               "objects[0].label: the recipe has no \"labels\" volume");
}

TEST_F(RecipeTest, ListsAllProblemsAtOnce) {
  auto r = parse(R"({"volume": "nope.nii", "objects": [{"name": "a", "value_range": [1, 0], "cube_size": 3},
                    {"name": "b", "value_range": [0, 1], "example": "nope.png"}]})");
  ASSERT_FALSE(r.ok());
  const std::string& m = r.error().message;
  EXPECT_NE(m.find("4 problem(s)"), std::string::npos) << m;
  for (const char* needle : {"volume: file not found", "objects[0].value_range: lo must be below hi",
                             "objects[0].cube_size", "objects[1].example: file not found"})
    EXPECT_NE(m.find(needle), std::string::npos) << needle << "\n" << m;
}

TEST_F(RecipeTest, InvalidJsonSaysSo) {
  auto r = parse("{\"volume\": ");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("r.json: not valid JSON"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace limner

namespace limner {
namespace {

TEST_F(RecipeTest, ColoursPerAxisAreTwoToFourAndPartOfTheSettingsHash) {
  const std::string body = R"("volume": "vol.nii.gz", "labels": "lab.nii.gz", "objects": [{"name": "a", "label": 1}])";
  auto three = parse("{" + body + "}");  // 3 by default: 81 cubes repeat visibly less than 16
  ASSERT_TRUE(three.ok()) << three.error().message;
  EXPECT_EQ(three->settings.colours, 3);
  auto two = parse(R"({"settings": {"colours": 2}, )" + body + "}");
  ASSERT_TRUE(two.ok()) << two.error().message;
  EXPECT_EQ(two->settings.colours, 2);
  EXPECT_NE(two->settings_json, three->settings_json);  // a rebake with other colours rebuilds the cubes
  expect_error(R"({"settings": {"colours": 5}, )" + body + "}", "settings.colours");
  expect_error(R"({"settings": {"colours": 1}, )" + body + "}", "settings.colours");
}

// The opacity-table size is a render setting: it does not enter the cubes' hash.
TEST_F(RecipeTest, OpacityEntriesAreTwoTo2048AndNotPartOfTheSettingsHash) {
  const std::string body = R"("volume": "vol.nii.gz", "labels": "lab.nii.gz", "objects": [{"name": "a", "label": 1}])";
  auto plain = parse("{" + body + "}");
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  EXPECT_EQ(plain->settings.opacity_entries, 256);
  auto small = parse(R"({"settings": {"opacity_entries": 64}, )" + body + "}");
  ASSERT_TRUE(small.ok()) << small.error().message;
  EXPECT_EQ(small->settings.opacity_entries, 64);
  EXPECT_EQ(plain->settings_json, small->settings_json);
  expect_error(R"({"settings": {"opacity_entries": 1}, )" + body + "}", "settings.opacity_entries");
  expect_error(R"({"settings": {"opacity_entries": 4096}, )" + body + "}", "settings.opacity_entries");
}

}  // namespace
}  // namespace limner

namespace limner {
namespace {

TEST_F(RecipeTest, SampleSourcesAndExamplePixelSize) {
  auto r = parse(with_object(R"({"name": "b", "label": 2, "sample": "example",
      "example": {"image": "ex.png", "pixel_mm": 0.25}})"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->objects[0].sample.source, SampleSpec::Source::automatic);  // "auto" by default
  EXPECT_FLOAT_EQ(r->objects[0].render_scale, 0.f);                       // chosen by the bake
  EXPECT_EQ(r->objects[1].sample.source, SampleSpec::Source::example);
  EXPECT_FLOAT_EQ(r->objects[1].example->pixel_mm, 0.25f);

  auto g = parse(with_object(R"({"name": "b", "label": 2, "sample": {"guided": true, "box": [0, 0, 0, 32, 32, 32]},
      "example": "ex.png"})"));
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_EQ(g->objects[1].sample.source, SampleSpec::Source::guided);
  EXPECT_EQ(g->objects[1].sample.kind, SampleSpec::Kind::box);

  auto s = parse(with_object(R"({"name": "b", "label": 2, "sample": "scan", "example": "ex.png"})"));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->objects[1].sample.source, SampleSpec::Source::scan);
  auto box = parse(with_object(R"({"name": "b", "label": 2, "sample": {"box": [0, 0, 0, 32, 32, 32]}})"));
  ASSERT_TRUE(box.ok()) << box.error().message;
  EXPECT_EQ(box->objects[1].sample.source, SampleSpec::Source::scan);  // a given box is the scan's

  expect_error(with_object(R"({"name": "b", "label": 2, "sample": "example"})"), "objects[1].sample");
  expect_error(with_object(R"({"name": "b", "label": 2, "sample": {"guided": true}})"), "needs an \"example\"");
  expect_error(with_object(R"({"name": "b", "label": 2, "sample": {"guided": 1}, "example": "ex.png"})"),
               "objects[1].sample.guided");
  expect_error(with_object(R"({"name": "b", "label": 2, "sample": "photo", "example": "ex.png"})"),
               "objects[1].sample");
  expect_error(with_object(R"({"name": "b", "label": 2, "example": {"image": "ex.png", "pixel_mm": 0}})"),
               "objects[1].example.pixel_mm");
}

}  // namespace
}  // namespace limner

namespace limner {
namespace {

// N objects of cube size 16 (atlas slot 18): 3 colours stack 6 layers per object.
std::string many_objects(int n, const std::string& settings) {
  std::string objects;
  for (int i = 1; i <= n; ++i)
    objects += std::string(i > 1 ? ", " : "") + R"({"name": "o)" + std::to_string(i) + R"(", "label": )" +
               std::to_string(i) + "}";
  return R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", )" + settings + R"("objects": [)" + objects + "]}";
}

TEST_F(RecipeTest, ColoursFitTheAtlasEveryPlayerTakes) {
  auto few = parse(many_objects(18, ""));  // 18 x 6 x 18 = 1944 texels deep
  ASSERT_TRUE(few.ok()) << few.error().message;
  EXPECT_EQ(few->settings.colours, 3);
  auto many = parse(many_objects(41, ""));  // 41 x 6 x 18 = 4428: 2 colours (41 x 18 = 738)
  ASSERT_TRUE(many.ok()) << many.error().message;
  EXPECT_EQ(many->settings.colours, 2);
  EXPECT_NE(few->settings_json.find("\"colours\":3"), std::string::npos);  // part of every cube hash
  EXPECT_NE(many->settings_json.find("\"colours\":2"), std::string::npos);
  expect_error(many_objects(41, R"("settings": {"colours": 3}, )"), "settings.colours: 3 colours give 81 cubes");
}

}  // namespace
}  // namespace limner

// Views survive a rebake: the bake carries the previous pack's VIEW section (byte for
// byte when nothing changes), adds the recipe's `views`, and when the rebake removes an object a
// view names, warns and keeps the view without it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "limner/pack.h"
#include "limner/pack_rewrite.h"
#include "limner/pipeline.h"
#include "limner/recipe.h"
#include "limner/view_section.h"
#include "limner/volume.h"

namespace limner {
namespace {

namespace fs = std::filesystem;

class BakeViews : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("limner_bake_views_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    Volume v;
    v.grid.dims = {16, 16, 16};
    LabelVolume l;
    l.grid = v.grid;
    for (int z = 0; z < 16; ++z)
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
          const int label = x < 8 ? 1 : 2;
          l.labels.push_back(label);
          v.data.push_back(float(label * 80 + (x + y + z) % 7));
        }
    ASSERT_TRUE(write_nifti((dir_ / "v.nii.gz").string(), v).ok());
    ASSERT_TRUE(write_nifti_labels((dir_ / "l.nii.gz").string(), l).ok());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static Result<Recipe> recipe(const std::string& objects, const std::string& views = "") {
    return parse_recipe(R"({"volume": "v.nii.gz", "labels": "l.nii.gz", "settings": {"seed": 3}, "objects": [)" +
                            objects + "]" + (views.empty() ? "" : R"(, "views": )" + views) + "}",
                        dir_.string());
  }
  static constexpr const char* kBoth =
      R"({"name": "a", "label": 1, "cube_size": 4}, {"name": "b", "label": 2, "cube_size": 4})";
  static constexpr const char* kOnlyB = R"({"name": "b", "label": 2, "cube_size": 4})";

  static Result<BakeReport> bake_to(const Recipe& r, const std::string& out, const std::string& reuse = "") {
    BakeOptions o;
    o.out = out;
    o.reuse = reuse;
    o.force = true;
    o.quiet = true;
    return bake(r, o);
  }
  static views::ViewSet views_of(const std::string& path) {
    auto reader = PackReader::open(path);
    EXPECT_TRUE(reader.ok());
    auto set = views::read_views(*reader);
    EXPECT_TRUE(set.ok()) << set.error().message;
    return set.ok() ? *set : views::ViewSet{};
  }
  static std::vector<std::byte> stored_view_section(const std::string& path) {
    auto reader = PackReader::open(path);
    const pack::SectionEntry* e = reader->find(pack::kKindViews);
    if (!e) return {};
    auto s = reader->stored_view(*e);
    return {s->begin(), s->end()};
  }
  static fs::path dir_;
};
fs::path BakeViews::dir_;

TEST_F(BakeViews, RecipeViewsLandInThePackAndSurviveRebakes) {
  const std::string pack = (dir_ / "p.limner").string();
  auto r = recipe(kBoth, R"([{"name": "axial", "mode": "slice", "plane": {"point": [8, 8, 4], "normal": [0, 0, 1]}},
                              {"name": "b alone", "mode": "volume", "orbit": {"yaw": 30},
                               "objects": [{"name": "a", "visible": false}]}])");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(bake_to(*r, pack).ok());
  auto set = views_of(pack);
  ASSERT_EQ(set.views.size(), 2u);
  EXPECT_EQ(set.views[0].name, "axial");
  EXPECT_TRUE(set.views[0].slice);
  EXPECT_EQ(set.views[1].objects.at(0).name, "a");
  auto reader = PackReader::open(pack);
  EXPECT_TRUE(reader->validate().ok());

  // A view added to the pack (as `limner-play views add` does), then a rebake without recipe
  // views over it: the section comes through byte for byte.
  {
    auto fp = fingerprint_pack(pack);
    views::ViewSet more = set;
    views::NamedView mine;
    mine.name = "mine";
    views::ObjectOverride o;
    o.name = "a";
    o.opacity = 0.25f;
    mine.objects = {o};
    more.views.push_back(mine);
    const std::string json = views::to_json(more);
    SectionChange c;
    c.kind = pack::kKindViews;
    c.bytes.resize(json.size());
    std::memcpy(c.bytes.data(), json.data(), json.size());
    ASSERT_TRUE(rewrite_pack(*PackReader::open(pack), *fp, std::span(&c, 1)).ok());
  }
  const auto before = stored_view_section(pack);
  auto plain = recipe(kBoth);
  ASSERT_TRUE(plain.ok());
  auto report = bake_to(*plain, pack);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_TRUE(report->warnings.empty());
  EXPECT_EQ(stored_view_section(pack), before);
  EXPECT_EQ(views_of(pack).views.size(), 3u);

  // --reuse carries them into a pack of another name too.
  const std::string other = (dir_ / "other.limner").string();
  ASSERT_TRUE(bake_to(*plain, other, pack).ok());
  EXPECT_EQ(stored_view_section(other), before);

  // The rebake removes object a: each view naming it warns, and keeps working without it.
  auto only_b = recipe(kOnlyB);
  ASSERT_TRUE(only_b.ok());
  report = bake_to(*only_b, pack);
  ASSERT_TRUE(report.ok()) << report.error().message;
  ASSERT_EQ(report->warnings.size(), 2u);
  EXPECT_EQ(report->warnings[0],
            "view 'b alone' names object 'a', which this bake no longer has; the view keeps working without it");
  set = views_of(pack);
  ASSERT_EQ(set.views.size(), 3u);
  EXPECT_TRUE(set.views[1].objects.empty());
  EXPECT_TRUE(set.views[2].objects.empty());
  EXPECT_EQ(set.views[2].name, "mine");
  EXPECT_TRUE(PackReader::open(pack)->validate().ok());
}

TEST_F(BakeViews, RecipeViewsAreCheckedLikeTheSection) {
  auto bad = recipe(kBoth, R"([{"name": "x", "mode": "slice", "zoom": 2}])");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("views[0].zoom: unknown key"), std::string::npos) << bad.error().message;
  bad = recipe(kBoth, R"([{"name": "x", "mode": "slice", "objects": [{"name": "skull", "visible": false}]}])");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("views[0].objects[0].name: \"skull\" is not an object of this recipe"),
            std::string::npos)
      << bad.error().message;
  bad = recipe(kBoth, R"({"name": "x"})");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("views: expected an array of views"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace limner

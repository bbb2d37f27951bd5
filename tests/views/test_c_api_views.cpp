// The C API's named views (limner.h "Named views") on the runtime fixture pack, headless: a saved
// view comes back as the same frame, names and refusals are reported, saves are safe.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fixture.h"
#include "limner/limner.h"
#include "limner/pack.h"
#include "limner/pack_rewrite.h"

namespace {

constexpr int kSize = 96;

class CApiViews : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("limner_capi_views_" + std::to_string(::getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "p.limner").string();
    limner::test::write_file(path_, limner::test::make_fixture().pack);
    ASSERT_EQ(limner_headless_create(kSize, kSize, &headless_), LIMNER_OK) << limner_last_error();
  }
  void TearDown() override {
    limner_headless_destroy(headless_);
    std::filesystem::remove_all(dir_);
  }

  std::vector<uint8_t> frame(limner_renderer* r) {
    EXPECT_EQ(limner_render(r, kSize, kSize), LIMNER_OK) << limner_last_error();
    std::vector<uint8_t> px(size_t(kSize) * kSize * 4);
    EXPECT_EQ(limner_headless_read_rgba(headless_, px.data()), LIMNER_OK);
    return px;
  }

  // A view unlike the defaults: slice mode off, turned camera, a clip plane, a hidden object.
  void edit(limner_renderer* r) {
    ASSERT_EQ(limner_set_orbit(r, 130, -20, 1.3f), LIMNER_OK);
    const float point[3] = {4, 4, 4}, normal[3] = {1, 0.2f, 0};
    ASSERT_EQ(limner_set_clip_plane(r, 0, point, normal, 1), LIMNER_OK);
    limner_object_params p{};
    ASSERT_EQ(limner_get_object_params(r, 0, &p), LIMNER_OK);
    p.visible = 0;
    ASSERT_EQ(limner_set_object_params(r, 0, &p), LIMNER_OK);
  }

  std::filesystem::path dir_;
  std::string path_;
  limner_headless* headless_ = nullptr;
};

TEST_F(CApiViews, ASavedViewRendersTheSameFrameOnAFreshRenderer) {
  limner_pack* pack = nullptr;
  ASSERT_EQ(limner_pack_open(path_.c_str(), &pack), LIMNER_OK) << limner_last_error();
  uint32_t count = 7;
  ASSERT_EQ(limner_pack_view_count(pack, &count), LIMNER_OK);
  EXPECT_EQ(count, 0u);
  limner_renderer* r = nullptr;
  ASSERT_EQ(limner_renderer_create(pack, nullptr, &r), LIMNER_OK) << limner_last_error();
  const std::vector<uint8_t> plain = frame(r);
  edit(r);
  const std::vector<uint8_t> edited = frame(r);
  ASSERT_NE(plain, edited);  // the edit shows, so the comparison below can fail
  ASSERT_EQ(limner_save_view(pack, r, "lesson"), LIMNER_OK) << limner_last_error();
  ASSERT_EQ(limner_pack_view_count(pack, &count), LIMNER_OK);
  ASSERT_EQ(count, 1u);
  const char* name = nullptr;
  ASSERT_EQ(limner_pack_view_name(pack, 0, &name), LIMNER_OK);
  EXPECT_STREQ(name, "lesson");
  limner_renderer_destroy(r);
  limner_pack_close(pack);

  ASSERT_EQ(limner_pack_open(path_.c_str(), &pack), LIMNER_OK) << limner_last_error();
  ASSERT_EQ(limner_renderer_create(pack, nullptr, &r), LIMNER_OK);
  EXPECT_EQ(frame(r), plain);
  uint32_t missing = 9;
  ASSERT_EQ(limner_apply_view(r, pack, "lesson", &missing), LIMNER_OK) << limner_last_error();
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(frame(r), edited);
  limner_renderer_destroy(r);
  limner_pack_close(pack);
}

TEST_F(CApiViews, NamesAndRefusalsAreReported) {
  limner_pack* pack = nullptr;
  ASSERT_EQ(limner_pack_open(path_.c_str(), &pack), LIMNER_OK);
  limner_renderer* r = nullptr;
  ASSERT_EQ(limner_renderer_create(pack, nullptr, &r), LIMNER_OK);
  EXPECT_EQ(limner_apply_view(r, pack, "nope", nullptr), LIMNER_ERROR_NOT_FOUND);
  EXPECT_NE(std::string(limner_last_error()).find("no view named 'nope' (the pack has no views)"), std::string::npos)
      << limner_last_error();
  ASSERT_EQ(limner_save_view(pack, r, "a"), LIMNER_OK) << limner_last_error();
  EXPECT_EQ(limner_save_view(pack, r, "a"), LIMNER_ERROR_INVALID_ARGUMENT);  // names are unique
  EXPECT_EQ(limner_save_view(pack, r, ""), LIMNER_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(limner_apply_view(r, pack, "b", nullptr), LIMNER_ERROR_NOT_FOUND);
  EXPECT_NE(std::string(limner_last_error()).find("(the pack has 'a')"), std::string::npos) << limner_last_error();
  ASSERT_EQ(limner_rename_view(pack, "a", "b"), LIMNER_OK) << limner_last_error();
  EXPECT_EQ(limner_apply_view(r, pack, "b", nullptr), LIMNER_OK) << limner_last_error();
  EXPECT_EQ(limner_remove_view(pack, "a"), LIMNER_ERROR_NOT_FOUND);
  ASSERT_EQ(limner_remove_view(pack, "b"), LIMNER_OK);
  uint32_t count = 1;
  ASSERT_EQ(limner_pack_view_count(pack, &count), LIMNER_OK);
  EXPECT_EQ(count, 0u);
  const char* name = "x";
  EXPECT_EQ(limner_pack_view_name(pack, 0, &name), LIMNER_ERROR_NOT_FOUND);
  EXPECT_EQ(name, nullptr);
  limner_renderer_destroy(r);
  limner_pack_close(pack);
}

TEST_F(CApiViews, ASaveIsRefusedWhenTheFileChangedOrCameFromMemory) {
  limner_pack* pack = nullptr;
  ASSERT_EQ(limner_pack_open(path_.c_str(), &pack), LIMNER_OK);
  limner_renderer* r = nullptr;
  ASSERT_EQ(limner_renderer_create(pack, nullptr, &r), LIMNER_OK);
  const auto before = limner::test::make_fixture().pack;
  {  // another program rewrites the pack (same bytes, new file): the fingerprint differs
    const std::string other = path_ + ".other";
    limner::test::write_file(other, before);
    std::filesystem::rename(other, path_);
  }
  EXPECT_NE(limner_save_view(pack, r, "a"), LIMNER_OK);
  EXPECT_NE(std::string(limner_last_error()).find("changed"), std::string::npos) << limner_last_error();
  limner_renderer_destroy(r);
  limner_pack_close(pack);

  ASSERT_EQ(limner_pack_open_memory(before.data(), before.size(), &pack), LIMNER_OK);
  ASSERT_EQ(limner_renderer_create(pack, nullptr, &r), LIMNER_OK);
  EXPECT_EQ(limner_save_view(pack, r, "a"), LIMNER_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(limner_last_error()).find("memory"), std::string::npos) << limner_last_error();
  EXPECT_EQ(limner_save_look(pack, r), LIMNER_ERROR_INVALID_ARGUMENT);
  limner_renderer_destroy(r);
  limner_pack_close(pack);
}

TEST_F(CApiViews, ABrokenViewSectionLeavesThePackUsable) {
  {  // a VIEW that is not JSON: the format library's checks pass it (it does not parse JSON)
    auto opened = limner::fingerprint_pack(path_);
    auto reader = limner::PackReader::open(path_);
    ASSERT_TRUE(opened && reader);
    limner::SectionChange c;
    c.kind = limner::pack::kKindViews;
    const std::string bad = "{\"views\": [{\"name\": 3}]}";
    c.bytes.resize(bad.size());
    std::memcpy(c.bytes.data(), bad.data(), bad.size());
    ASSERT_TRUE(limner::rewrite_pack(*reader, *opened, std::span(&c, 1)));
  }
  limner_pack* pack = nullptr;
  ASSERT_EQ(limner_pack_open(path_.c_str(), &pack), LIMNER_OK) << limner_last_error();
  uint32_t count = 5;
  EXPECT_EQ(limner_pack_view_count(pack, &count), LIMNER_ERROR_BAD_INPUT);
  EXPECT_NE(std::string(limner_last_error()).find("VIEW"), std::string::npos) << limner_last_error();
  limner_renderer* r = nullptr;
  ASSERT_EQ(limner_renderer_create(pack, nullptr, &r), LIMNER_OK) << limner_last_error();
  EXPECT_EQ(limner_apply_view(r, pack, "a", nullptr), LIMNER_ERROR_BAD_INPUT);
  EXPECT_EQ(limner_save_view(pack, r, "a"), LIMNER_ERROR_BAD_INPUT);  // never overwrites views it cannot read
  EXPECT_EQ(limner_render(r, kSize, kSize), LIMNER_OK);
  limner_renderer_destroy(r);
  limner_pack_close(pack);
}

TEST_F(CApiViews, CameraOrbitInvertsSetOrbit) {
  limner_pack* pack = nullptr;
  ASSERT_EQ(limner_pack_open(path_.c_str(), &pack), LIMNER_OK);
  limner_renderer* r = nullptr;
  ASSERT_EQ(limner_renderer_create(pack, nullptr, &r), LIMNER_OK);
  const std::array<std::array<float, 3>, 2> orbits = {{{60, 25, 1}, {-150, -40, 2.5f}}};
  for (const auto& o : orbits) {
    ASSERT_EQ(limner_set_orbit(r, o[0], o[1], o[2]), LIMNER_OK);
    limner_camera c{};
    ASSERT_EQ(limner_get_camera(r, &c), LIMNER_OK);
    float yaw = 0, pitch = 0, distance = 0;
    ASSERT_EQ(limner_camera_orbit(pack, &c, &yaw, &pitch, &distance), LIMNER_OK);
    EXPECT_NEAR(yaw, o[0], 1e-3);
    EXPECT_NEAR(pitch, o[1], 1e-3);
    EXPECT_NEAR(distance, o[2], 1e-4);
  }
  limner_renderer_destroy(r);
  limner_pack_close(pack);
}

}  // namespace

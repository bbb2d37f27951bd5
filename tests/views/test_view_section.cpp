// The VIEW schema: strict (unknown keys, types, ranges refused with the JSON path), names
// 1..63 UTF-8 bytes and unique, floats round-trip exactly, version 1 only.
#include <gtest/gtest.h>

#include <cstring>

#include "limner/view_section.h"

namespace limner::views {
namespace {

NamedView named(const std::string& name) {
  NamedView v;
  v.name = name;
  return v;
}

std::string wrap(const std::string& view) { return R"({"version":1,"views":[)" + view + "]}"; }

Error refusal(const std::string& json) {
  auto r = parse_views(json);
  EXPECT_FALSE(r.ok()) << json;
  return r.ok() ? Error{} : r.error();
}

TEST(ViewSection, MinimalViewTakesDefaults) {
  auto set = parse_views(wrap(R"({"name":"axial","mode":"slice"})"));
  ASSERT_TRUE(set.ok()) << set.error().message;
  ASSERT_EQ(set->views.size(), 1u);
  EXPECT_EQ(set->views[0].name, "axial");
  EXPECT_TRUE(set->views[0].slice);
  EXPECT_FALSE(set->views[0].camera.has_value());
  EXPECT_TRUE(set->views[0].clip_planes.empty());
}

TEST(ViewSection, UnknownKeysAreRefusedWithTheirPath) {
  EXPECT_EQ(refusal(R"({"version":1,"views":[],"extra":0})").message, "VIEW.extra: unknown key");
  EXPECT_EQ(refusal(wrap(R"({"name":"a","mode":"volume","camera":{"eye":[0,0,1],"target":[0,0,0],"zoom":2}})")).message,
            "VIEW.views[0].camera.zoom: unknown key");
  EXPECT_EQ(refusal(wrap(R"({"name":"a","mode":"volume","objects":[{"name":"skull","alpha":1}]})")).message,
            "VIEW.views[0].objects[0].alpha: unknown key");
}

TEST(ViewSection, TypesAndRangesAreChecked) {
  EXPECT_EQ(refusal(wrap(R"({"name":"a","mode":"top"})")).message,
            "VIEW.views[0].mode: must be \"slice\" or \"volume\", not \"top\"");
  EXPECT_EQ(refusal(wrap(R"({"name":"a","mode":"slice","sample_distance":9})")).message,
            "VIEW.views[0].sample_distance: must be 0.05..8 voxels");
  EXPECT_EQ(refusal(wrap(R"({"name":"a","mode":"slice","plane":{"point":[0,0,0],"normal":[0,0,0]}})")).message,
            "VIEW.views[0].plane.normal: must not be the zero vector");
  EXPECT_EQ(refusal(wrap(R"({"name":"a","mode":"slice","background":[0,0,"1",1]})")).message,
            "VIEW.views[0].background[2]: must be a number");
  EXPECT_EQ(refusal(wrap(R"({"name":"a","mode":"slice","clip_planes":[{},{},{},{},{}]})")).message,
            "VIEW.views[0].clip_planes: must be an array of at most 4 planes");
  EXPECT_EQ(refusal(wrap(R"({"name":"a","mode":"volume","camera":{"eye":[1,1,1],"target":[1,1,1]}})")).message,
            "VIEW.views[0].camera: eye and target coincide");
  EXPECT_EQ(
      refusal(wrap(R"({"name":"a","mode":"volume","camera":{"eye":[1,1,1],"target":[0,0,0]},"orbit":{}})")).message,
      "VIEW.views[0]: has both camera and orbit; give one");
}

TEST(ViewSection, NamesAreNonEmptyShortUniqueUtf8) {
  EXPECT_EQ(refusal(wrap(R"({"name":"","mode":"slice"})")).message,
            "VIEW.views[0].name: a view name must not be empty");
  const std::string n63(63, 'x'), n64(64, 'x');
  EXPECT_TRUE(parse_views(wrap(R"({"name":")" + n63 + R"(","mode":"slice"})")).ok());
  EXPECT_NE(refusal(wrap(R"({"name":")" + n64 + R"(","mode":"slice"})")).message.find("at most 63 bytes"),
            std::string::npos);
  EXPECT_EQ(refusal(wrap(R"({"name":"a","mode":"slice"},{"name":"a","mode":"volume"})")).message,
            "VIEW.views[1].name: 'a' is the name of an earlier view");
  EXPECT_EQ(refusal(wrap(R"({"name":"a\tb","mode":"slice"})")).message,
            "VIEW.views[0].name: a view name must not contain control characters");
  ViewSet set;
  set.views.push_back(named("skull removed"));
  EXPECT_EQ(check_new_name(set, "skull removed"), "the pack already has a view named 'skull removed'");
  EXPECT_EQ(check_new_name(set,
                           "sch\xc3\xa4"
                           "del"),
            "");                                                            // UTF-8
  EXPECT_EQ(check_new_name(set, "bad \xc3"), "a view name must be UTF-8");  // cut inside a character
}

TEST(ViewSection, OnlyVersionOneIsRead) {
  auto r = parse_views(R"({"version":2,"views":[]})");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::unsupported_version);
  EXPECT_EQ(r.error().message, "VIEW.version: is 2; this reader knows version 1");
  EXPECT_FALSE(parse_views(R"({"views":[]})").ok());
  EXPECT_FALSE(parse_views("[1,2").ok());
}

TEST(ViewSection, FloatsRoundTripBitForBit) {
  NamedView v;
  v.name = "every field";
  v.camera = Camera{{0.1f, 1.0f / 3.0f, 1e-7f}, {16, 16, 16}, {0, 0.70710677f, 0.70710677f}, 33.3f};
  v.plane = Plane{{1.1f, 2.2f, 3.3f}, {0.26726124f, 0.5345225f, 0.8017837f}};
  v.slice_view = SliceView{{-1.25f, 3.0e-3f}, 1.7f, 12.5f};
  v.clip_planes = {Plane{{19.2f, 16, 16}, {1, 0, 0}}};
  v.ellipsoid = Ellipsoid{{16, 16, 16}, {9.6f, 9.6f, 9.6f}, 0.1f};
  ObjectOverride o;
  o.name = "red";
  o.opacity = 0.4f, o.visible = false, o.silhouette_rgb = Vec3{0.2f, 0.3f, 0.4f};
  v.objects = {o};
  v.light = Light{{-0.4f, 0.6f, 1.0f}, false};
  v.background = std::array<float, 4>{0.1f, 0.2f, 0.3f, 1};
  v.sample_distance = 0.7f;
  ViewSet set;
  set.views = {v};
  auto back = parse_views(to_json(set));
  ASSERT_TRUE(back.ok()) << back.error().message;
  const NamedView& w = back->views.at(0);
  auto same = [](const auto& a, const auto& b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  EXPECT_TRUE(same(w.camera->eye, v.camera->eye));
  EXPECT_TRUE(same(w.camera->up, v.camera->up));
  EXPECT_EQ(w.camera->fov, v.camera->fov);
  EXPECT_TRUE(same(w.plane->normal, v.plane->normal));
  EXPECT_EQ(w.slice_view->pan[1], v.slice_view->pan[1]);
  EXPECT_TRUE(same(w.clip_planes.at(0).point, v.clip_planes[0].point));
  EXPECT_TRUE(same(w.ellipsoid->radii, v.ellipsoid->radii));
  EXPECT_EQ(w.objects.at(0).opacity, 0.4f);
  EXPECT_EQ(w.objects[0].visible, false);
  EXPECT_FALSE(w.objects[0].ambient.has_value());
  EXPECT_FALSE(w.light->view_relative);
  EXPECT_EQ(*w.sample_distance, 0.7f);
  EXPECT_EQ(to_json(*back), to_json(set));  // and the text is stable
}

}  // namespace
}  // namespace limner::views

// Where "auto" takes an object's 3D sample from: the example's solid where the scalar scan has
// no contrast of its own, the solid guided by the scan where it has, and the scan itself for
// colour samples, value ranges and examples too small for a solid.
#include <gtest/gtest.h>

#include "pipeline/pipeline_internal.h"

namespace limner::detail {
namespace {

using Source = SampleSpec::Source;

Volume scan_box(int64_t side, int channels = 1) {
  Volume v;
  v.grid.dims = {side, side, side};
  v.channels = channels;
  v.data.assign(size_t(side * side * side * channels), 0.0f);
  return v;
}

Source chosen(const ObjectSpec& o, const Volume& sample, double contrast, bool working = true) {
  auto s = choose_texture_source(o, sample, contrast, true, working);
  EXPECT_TRUE(s.ok()) << s.error().message;
  return s.ok() ? *s : Source::automatic;
}

TEST(TextureSource, AutoFollowsTheScansContrast) {
  ObjectSpec o;  // sample "auto"
  EXPECT_EQ(chosen(o, scan_box(64), 0.01), Source::example);
  EXPECT_EQ(chosen(o, scan_box(64), kTextureContrastThreshold), Source::guided);
  EXPECT_EQ(chosen(o, scan_box(64), 0.3), Source::guided);
}

TEST(TextureSource, AutoKeepsTheScanWhereNoSolidCanServe) {
  ObjectSpec o;
  EXPECT_EQ(chosen(o, scan_box(64, 3), 1.0), Source::scan);      // a colour sample is the material
  EXPECT_EQ(chosen(o, scan_box(64), 0.3, false), Source::scan);  // an example too small for a solid
  EXPECT_EQ(chosen(o, scan_box(64), 0.01, false), Source::scan);
  EXPECT_EQ(chosen(o, scan_box(16), 0.3), Source::scan);    // too small to guide three levels
  EXPECT_EQ(chosen(o, scan_box(0), 0.3), Source::example);  // no scan sample at all
  ObjectSpec range;
  range.by_value_range = true;
  EXPECT_EQ(chosen(range, scan_box(64), 0.01), Source::scan);
}

TEST(TextureSource, AnExplicitSourceIsKept) {
  ObjectSpec o;
  o.sample.source = Source::scan;
  EXPECT_EQ(chosen(o, scan_box(64), 0.01), Source::scan);
  o.sample.source = Source::example;
  EXPECT_EQ(chosen(o, scan_box(64), 0.3), Source::example);
  o.sample.source = Source::guided;
  EXPECT_EQ(chosen(o, scan_box(64), 0.01), Source::guided);
  EXPECT_FALSE(choose_texture_source(o, scan_box(64), 0.01, true, false).ok());  // no solid possible
}

}  // namespace
}  // namespace limner::detail

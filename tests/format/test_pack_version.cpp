// Identifier, versions, features and the structural rules: each failure has its own error code.
#include "limner/pack_gpu.h"
#include "limner/pack_views.h"
#include "test_util.h"

namespace limner {
namespace {

using test::entry_of;
using test::header_of;
using test::reseal;
using test::set_entry;
using test::set_header;

size_t index_of_kind(const std::vector<std::byte>& b, uint32_t kind) {
  for (size_t i = 0; i < header_of(b).section_count; ++i)
    if (entry_of(b, i).kind == kind) return i;
  ADD_FAILURE() << "no section " << fourcc_string(kind);
  return 0;
}

Error open_error(const std::vector<std::byte>& b) {
  auto r = PackReader::open_memory(b);
  EXPECT_FALSE(r.ok());
  return r.ok() ? Error{} : r.error();
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(Identifier, WrongMagicIsNotAPack) {
  auto b = test::small_pack();
  b[3] = std::byte{'X'};
  EXPECT_EQ(open_error(b).code, Errc::not_a_pack);
  std::vector<std::byte> text(200, std::byte{'a'});
  EXPECT_EQ(open_error(text).code, Errc::not_a_pack);
}

TEST(Identifier, TextModeMangledIdentifierIsNamed) {
  auto b = test::small_pack();
  b.erase(b.begin() + 8);  // CR LF -> LF, as a text-mode transfer would
  const Error e = open_error(b);
  EXPECT_EQ(e.code, Errc::not_a_pack);
  EXPECT_TRUE(contains(e.message, "text mode")) << e.message;
}

TEST(Version, NewerMajorIsRefusedNamingBothVersions) {
  auto b = test::small_pack();
  auto h = header_of(b);
  h.version_major = 2;
  h.version_minor = 0;
  set_header(b, h);
  reseal(b);
  const Error e = open_error(b);
  EXPECT_EQ(e.code, Errc::unsupported_version);
  const std::string reader = std::to_string(pack::kVersionMajor) + "." + std::to_string(pack::kVersionMinor);
  EXPECT_TRUE(contains(e.message, "pack format 2.0 is newer than this reader (" + reader + ")")) << e.message;
}

TEST(Version, AtlasGutterIsARequiredFeature) {
  // 1.1 atlases with gutters require the feature, so a 1.0 reader refuses them instead of
  // reading every cube one texel off; a gutter without the feature bit is corrupt.
  PackWriter w;
  SectionShape as = test::shape3(pack::kElemU8, 12, 12, 3);  // S = 3: a 1-texel cube with its gutter
  as.channels = 4;
  as.params[pack::kAtlasSlotSize] = 3;
  as.params[pack::kAtlasSetCount] = 1;
  as.params[pack::kAtlasColours] = 2;
  as.params[pack::kAtlasLayersPerSet] = 1;
  as.params[pack::kAtlasGutter] = 1;
  std::vector<uint8_t> atlas(12 * 12 * 3 * 4, 7);
  ASSERT_TRUE(w.add(pack::kKindAtlas, 0, as, test::bytes_of(atlas)).ok());
  auto b = w.finish_memory();
  {
    auto r = PackReader::open_memory(b);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(header_of(b).required_features & pack::kFeatureAtlasGutter);
  }
  auto h = header_of(b);
  h.required_features &= ~uint64_t(pack::kFeatureAtlasGutter);
  set_header(b, h);
  reseal(b);
  const Error err = open_error(b);
  EXPECT_EQ(err.code, Errc::corrupt);
  EXPECT_TRUE(contains(err.message, "atlas-gutter feature")) << err.message;
  as.params[pack::kAtlasSlotSize] = 2;  // too small for any cube with a gutter
  PackWriter small;
  EXPECT_FALSE(small.add(pack::kKindAtlas, 0, as, test::bytes_of(atlas)).ok());
}

// The pack `b` with `bit` cleared from its required features (and resealed) is corrupt, and the
// message names the feature.
void expect_corrupt_without(std::vector<std::byte> b, uint64_t bit, const std::string& feature) {
  auto h = header_of(b);
  h.required_features &= ~bit;
  set_header(b, h);
  reseal(b);
  const Error err = open_error(b);
  EXPECT_EQ(err.code, Errc::corrupt);
  EXPECT_TRUE(contains(err.message, feature + " feature")) << err.message;
}

TEST(Version, ObliqueTilingIsARequiredFeature) {
  // An oblique TILE requires the feature, so an older reader refuses the pack instead of drawing
  // every texture on the axis-aligned lattice; the orientation without the bit is corrupt, and an
  // orientation other than 0 or 1 is refused when added.
  PackWriter w;
  SectionShape ts = test::shape3(pack::kElemU8, 2, 2, 1);
  ts.params[pack::kTilingColours] = 2;
  ts.params[pack::kTilingOrientation] = pack::kTilingOblique;
  std::vector<uint8_t> tile = {0, 1, 2, 4};
  ASSERT_TRUE(w.add(pack::kKindTiling, 0, ts, test::bytes_of(tile)).ok());
  auto b = w.finish_memory();
  {
    auto r = PackReader::open_memory(b);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(header_of(b).required_features & pack::kFeatureObliqueTiling);
    auto t = read_tiling(*r);
    ASSERT_TRUE(t.ok()) << t.error().message;
    EXPECT_TRUE(t->oblique);
  }
  expect_corrupt_without(b, pack::kFeatureObliqueTiling, "oblique-tiling");
  ts.params[pack::kTilingOrientation] = 2;
  PackWriter other;
  const auto added = other.add(pack::kKindTiling, 0, ts, test::bytes_of(tile));
  ASSERT_FALSE(added.ok());
  EXPECT_TRUE(contains(added.error().message, "orientation (params[4])")) << added.error().message;
}

TEST(Version, MetricLookupIsARequiredFeature) {
  // A metric TILE requires the feature, so an older reader refuses the pack instead of drawing
  // every texture squashed on anisotropic voxels; the space without the bit is corrupt, and a
  // space other than 0 or 1 is refused when added.
  PackWriter w;
  SectionShape ts = test::shape3(pack::kElemU8, 2, 2, 1);
  ts.params[pack::kTilingColours] = 2;
  ts.params[pack::kTilingSpace] = pack::kTilingMetricSpace;
  std::vector<uint8_t> tile = {0, 1, 2, 4};
  ASSERT_TRUE(w.add(pack::kKindTiling, 0, ts, test::bytes_of(tile)).ok());
  auto b = w.finish_memory();
  {
    auto r = PackReader::open_memory(b);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(header_of(b).required_features & pack::kFeatureMetricLookup);
    EXPECT_FALSE(header_of(b).required_features & pack::kFeatureObliqueTiling);
    auto t = read_tiling(*r);
    ASSERT_TRUE(t.ok()) << t.error().message;
    EXPECT_EQ(t->lookup_space, uint32_t(pack::kTilingMetricSpace));
  }
  expect_corrupt_without(b, pack::kFeatureMetricLookup, "metric-lookup");
  ts.params[pack::kTilingSpace] = 2;
  PackWriter other;
  const auto added = other.add(pack::kKindTiling, 0, ts, test::bytes_of(tile));
  ASSERT_FALSE(added.ok());
  EXPECT_TRUE(contains(added.error().message, "lookup space (params[5])")) << added.error().message;
}

TEST(Version, VolumeOffsetIsARequiredFeature) {
  // u16 voxels 0..2 with offset -1024 are the values -1024..-1022: the view and validation add the
  // offset; without the bit the pack is corrupt; an f32 SVOL with an offset is refused when added.
  PackWriter w;
  SectionShape vs = test::shape3(pack::kElemU16, 3, 1, 1);
  vs.value_range[0] = -1024, vs.value_range[1] = -1022;
  vs.params[pack::kVolumeValueOffset] = uint32_t(int32_t(-1024));
  std::vector<uint16_t> voxels = {0, 1, 2};
  ASSERT_TRUE(w.add(pack::kKindVolume, 0, vs, test::bytes_of(voxels)).ok());
  auto b = w.finish_memory();
  {
    auto r = PackReader::open_memory(b);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(header_of(b).required_features & pack::kFeatureVolumeOffset);
    auto v = read_volume(*r);
    ASSERT_TRUE(v.ok()) << v.error().message;
    EXPECT_EQ(v->value_offset, -1024);
    EXPECT_TRUE(check_volume_values(*v).ok());  // -1024..-1022 lie in the range
  }
  expect_corrupt_without(b, pack::kFeatureVolumeOffset, "volume-offset");
  SectionShape fs = test::shape3(pack::kElemF32, 3, 1, 1);
  fs.params[pack::kVolumeValueOffset] = 5;
  std::vector<float> floats = {0, 1, 2};
  PackWriter other;
  const auto added = other.add(pack::kKindVolume, 0, fs, test::bytes_of(floats));
  ASSERT_FALSE(added.ok());
  EXPECT_TRUE(contains(added.error().message, "value offset (params[0]) must be 0 for f32")) << added.error().message;
}

TEST(Version, DerivedGradientsAreARequiredFeature) {
  // SVOL params[1] = 1: the pack has no GRAD and the player derives it. The writer sets the bit; a
  // pack without it is corrupt, a GRAD beside the flag fails validation, and params[1] other than
  // 0 or 1 is refused when added.
  const std::array<uint32_t, 3> dims{4, 3, 2};
  std::vector<uint8_t> voxels(24);
  for (size_t i = 0; i < voxels.size(); ++i) voxels[i] = uint8_t(i * 7);
  SectionShape vs = test::shape3(pack::kElemU8, 4, 3, 2);
  vs.value_range[0] = 0, vs.value_range[1] = 161;
  vs.params[pack::kVolumeGradients] = pack::kGradientsDerived;
  const StoredVolume stored{dims, {1, 1, 1}, pack::kElemU8, 0, 161, test::bytes_of(voxels)};
  auto pack_with = [&](pack::VolumeGradients gradients) {
    PackWriter w;
    EXPECT_TRUE(w.add(pack::kKindVolume, 0, vs, test::bytes_of(voxels)).ok());
    EXPECT_TRUE(add_gpu_sections(w, stored, {}, pack::kCodecNone, gradients).ok());
    return w.finish_memory();
  };
  auto b = pack_with(pack::kGradientsDerived);
  {
    auto r = PackReader::open_memory(b);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(header_of(b).required_features & pack::kFeatureDerivedGradients);
    EXPECT_EQ(r->find(pack::kKindGradients), nullptr);
    EXPECT_TRUE(read_volume(*r)->gradients_derived);
    EXPECT_TRUE(r->validate().ok());
  }
  expect_corrupt_without(b, pack::kFeatureDerivedGradients, "derived-gradients");
  {
    auto both = pack_with(pack::kGradientsStored);  // GRAD written, SVOL still says derived
    auto r = PackReader::open_memory(both);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const auto st = r->validate();
    ASSERT_FALSE(st.ok());
    EXPECT_TRUE(contains(st.error().message, "GRAD section present")) << st.error().message;
  }
  vs.params[pack::kVolumeGradients] = 2;
  PackWriter other;
  const auto added = other.add(pack::kKindVolume, 0, vs, test::bytes_of(voxels));
  ASSERT_FALSE(added.ok());
  EXPECT_TRUE(contains(added.error().message, "gradients (params[1])")) << added.error().message;
}

TEST(Version, LookupAxisScaleKeepsTexelsCubicInMillimetres) {
  const float spacing[3] = {0.5f, 1.0f, 2.0f};  // mean edge cbrt(1) = 1 mm
  float a[3];
  pack::lookup_axis_scale(pack::kTilingMetricSpace, spacing, a);
  EXPECT_FLOAT_EQ(a[0], 0.5f);
  EXPECT_FLOAT_EQ(a[1], 1.0f);
  EXPECT_FLOAT_EQ(a[2], 2.0f);
  pack::lookup_axis_scale(pack::kTilingVoxelSpace, spacing, a);
  EXPECT_FLOAT_EQ(a[0], 1.0f);
  EXPECT_FLOAT_EQ(a[2], 1.0f);
  const float cubic[3] = {0.7f, 0.7f, 0.7f};  // cubic voxels: the same lookup either way
  pack::lookup_axis_scale(pack::kTilingMetricSpace, cubic, a);
  EXPECT_NEAR(a[0], 1.0f, 1e-6f);
  EXPECT_NEAR(a[2], 1.0f, 1e-6f);
}

TEST(Version, NewerMinorWithUnknownKindOpens) {
  auto b = test::small_pack();
  const size_t t = index_of_kind(b, pack::kKindTiling);
  auto e = entry_of(b, t);
  e.kind = pack::fourcc('N', 'E', 'W', 'K');
  e.element_type = 99;  // a type a later minor might add for its kind
  set_entry(b, t, e);
  auto h = header_of(b);
  h.version_minor = 7;
  set_header(b, h);
  reseal(b);
  auto r = PackReader::open_memory(b);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->version_minor(), 7);
  EXPECT_NE(r->find(pack::fourcc('N', 'E', 'W', 'K')), nullptr) << "unknown kinds are listed";
  EXPECT_TRUE(r->validate().ok());
  auto vol = r->read(*r->find(pack::kKindVolume));
  ASSERT_TRUE(vol.ok());
  EXPECT_EQ(vol->as<uint8_t>()[4], 12);
}

TEST(Version, NewerMinorFixtureWithLargerHeaderAndEntries) {
  auto r = PackReader::open(LIMNER_GOLDEN_DIR "/future_v1_1.limner");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->version_minor(), 1);
  EXPECT_EQ(r->header().header_size, 192u);
  EXPECT_EQ(r->header().entry_size, 160u);
  ASSERT_EQ(r->sections().size(), 2u);
  EXPECT_EQ(fourcc_string(r->sections()[0].kind), "FUTR");
  EXPECT_TRUE(r->validate().ok());
  auto vol = r->read(*r->find(pack::kKindVolume));
  ASSERT_TRUE(vol.ok());
  EXPECT_EQ(vol->size(), 8u * 6 * 4);
  EXPECT_EQ(vol->as<uint8_t>()[1 + 8 * (2 + 6 * 3)], uint8_t((7 + 26 + 87) % 251));
}

TEST(Version, UnknownRequiredFeatureIsRefusedUnknownOptionalIsNot) {
  auto b = test::small_pack();
  auto h = header_of(b);
  h.required_features |= 1ull << 9;
  set_header(b, h);
  reseal(b);
  EXPECT_EQ(open_error(b).code, Errc::unsupported_feature);
  h.required_features &= ~(1ull << 9);
  h.optional_features |= 1ull << 9;
  set_header(b, h);
  reseal(b);
  EXPECT_TRUE(PackReader::open_memory(b).ok());
}

TEST(Structure, OverlappingSections) {
  auto b = test::small_pack();
  auto a = entry_of(b, 1), c = entry_of(b, 2);
  c.offset = a.offset;  // TILE placed on top of SVOL
  set_entry(b, 2, c);
  reseal(b);
  const Error e = open_error(b);
  EXPECT_EQ(e.code, Errc::corrupt);
  EXPECT_TRUE(contains(e.message, "overlaps")) << e.message;
  EXPECT_TRUE(contains(e.message, "section ")) << e.message;
}

TEST(Structure, SectionOverlappingTheTableOrHeader) {
  auto b = test::small_pack();
  auto e = entry_of(b, 1);
  e.offset = header_of(b).table_offset;
  set_entry(b, 1, e);
  reseal(b);
  EXPECT_EQ(open_error(b).code, Errc::corrupt);
  b = test::small_pack();
  e = entry_of(b, 1);
  e.offset = 64;
  set_entry(b, 1, e);
  reseal(b);
  EXPECT_TRUE(contains(open_error(b).message, "header"));
}

TEST(Structure, MisalignedRawSection) {
  auto b = test::small_pack();
  const size_t v = index_of_kind(b, pack::kKindVolume);
  auto e = entry_of(b, v);
  e.offset += 8;
  set_entry(b, v, e);
  reseal(b);
  const Error err = open_error(b);
  EXPECT_EQ(err.code, Errc::corrupt);
  EXPECT_TRUE(contains(err.message, "multiple of 64")) << err.message;
  EXPECT_TRUE(contains(err.message, "SVOL")) << err.message;
  EXPECT_TRUE(contains(err.message, "byte " + std::to_string(e.offset))) << err.message;
}

TEST(Structure, OutOfBoundsAndOverflowingSizes) {
  auto b = test::small_pack();
  auto e = entry_of(b, 1);
  e.offset = 0xFFFFFFFFFFFFFFC0ull;  // offset + size would wrap
  set_entry(b, 1, e);
  reseal(b);
  EXPECT_EQ(open_error(b).code, Errc::corrupt);
  b = test::small_pack();
  e = entry_of(b, 1);
  e.stored_size = e.raw_size = ~0ull - 7;
  set_entry(b, 1, e);
  reseal(b);
  EXPECT_EQ(open_error(b).code, Errc::corrupt);
  b = test::small_pack();
  auto h = header_of(b);
  h.section_count = 0xFFFFFFFF;
  set_header(b, h);
  reseal(b);
  EXPECT_EQ(open_error(b).code, Errc::corrupt);
}

TEST(Structure, ShapeMustMatchRawSize) {
  auto b = test::small_pack();
  const size_t v = index_of_kind(b, pack::kKindVolume);
  auto e = entry_of(b, v);
  e.dims[0] += 1;
  set_entry(b, v, e);
  reseal(b);
  EXPECT_EQ(open_error(b).code, Errc::corrupt);
  b = test::small_pack();
  e = entry_of(b, v);
  e.codec = 9;
  set_entry(b, v, e);
  reseal(b);
  EXPECT_TRUE(contains(open_error(b).message, "codec"));
}

TEST(Structure, ZstdSectionNeedsTheFeatureBit) {
  auto b = test::small_pack();
  auto h = header_of(b);
  h.required_features = 0;
  set_header(b, h);
  reseal(b);
  EXPECT_EQ(open_error(b).code, Errc::corrupt);
}

TEST(Structure, ZstdFrameMustHoldRawSize) {
  auto b = test::small_pack();
  const size_t m = index_of_kind(b, pack::kKindMeta);
  auto e = entry_of(b, m);
  e.raw_size = 1ull << 40;  // an absurd claim must be refused before allocating
  set_entry(b, m, e);
  reseal(b);
  auto r = PackReader::open_memory(b);
  ASSERT_TRUE(r.ok());
  auto d = r->read(r->sections()[m]);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, Errc::corrupt);
  EXPECT_EQ(r->validate().error().code, Errc::corrupt);
}

TEST(Checksums, HeaderTableAndSectionEachMismatch) {
  auto b = test::small_pack();
  b[100] ^= std::byte{1};  // reserved header byte: only the checksum notices
  Error e = open_error(b);
  EXPECT_EQ(e.code, Errc::checksum_mismatch);
  EXPECT_TRUE(contains(e.message, "header")) << e.message;

  b = test::small_pack();
  const uint64_t table = header_of(b).table_offset;
  b[table + 120] ^= std::byte{1};  // reserved entry byte
  e = open_error(b);
  EXPECT_EQ(e.code, Errc::checksum_mismatch);
  EXPECT_TRUE(contains(e.message, "table")) << e.message;

  b = test::small_pack();
  const size_t v = index_of_kind(b, pack::kKindVolume);
  b[entry_of(b, v).offset + 3] ^= std::byte{1};
  auto r = PackReader::open_memory(b);
  ASSERT_TRUE(r.ok());
  Status s = r->validate();
  EXPECT_EQ(s.error().code, Errc::checksum_mismatch);
  EXPECT_TRUE(contains(s.error().message, "SVOL")) << s.error().message;
  auto verified = PackReader::open_memory(b, ReaderOptions{.verify_checksums = true});
  EXPECT_EQ(verified.error().code, Errc::checksum_mismatch);
}

TEST(Validate, PayloadRules) {
  // A tiling value outside the cube set, with a consistent checksum, is still corrupt.
  auto b = test::small_pack();
  const size_t t = index_of_kind(b, pack::kKindTiling);
  auto e = entry_of(b, t);
  b[e.offset] = std::byte{16};
  e.checksum = xxhash64(b.data() + e.offset, e.stored_size);
  set_entry(b, t, e);
  reseal(b);
  auto r = PackReader::open_memory(b);
  ASSERT_TRUE(r.ok());
  Status s = r->validate();
  EXPECT_EQ(s.error().code, Errc::corrupt);
  EXPECT_TRUE(contains(s.error().message, "cube 16")) << s.error().message;
}

TEST(Errors, CodesAreDistinct) {
  EXPECT_STREQ(errc_name(Errc::not_a_pack), "not_a_pack");
  EXPECT_STREQ(errc_name(Errc::unsupported_version), "unsupported_version");
  EXPECT_EQ(fourcc_string(pack::kKindAtlas), "ATLS");
  EXPECT_EQ(fourcc_string(0x01424100u), "\\x00AB\\x01");
}

}  // namespace
}  // namespace limner

// The committed golden pack of format 1.0: every later reader must open it and return the same
// views, byte for byte. Expected values are recomputed here from the formulas (golden_content.h)
// and literal tables, never by running the writer.
#include <set>

#include "golden_content.h"
#include "test_util.h"

namespace limner {
namespace {

namespace g = limner::golden;
const std::string kGolden = LIMNER_GOLDEN_DIR "/golden_v1_0.limner";

class Golden : public ::testing::Test {
 protected:
  void SetUp() override {
    auto r = PackReader::open(kGolden);
    ASSERT_TRUE(r.ok()) << r.error().message;
    reader_ = std::make_unique<PackReader>(std::move(r).value());
  }
  std::span<const std::byte> view(uint32_t kind) {
    const pack::SectionEntry* e = reader_->find(kind);
    EXPECT_NE(e, nullptr) << fourcc_string(kind);
    if (!e) return {};
    EXPECT_EQ(e->codec, pack::kCodecNone);
    auto v = reader_->raw_view(*e);
    EXPECT_TRUE(v.ok());
    return v.ok() ? *v : std::span<const std::byte>{};
  }
  std::unique_ptr<PackReader> reader_;
};

TEST_F(Golden, HeaderAndTable) {
  const auto& h = reader_->header();
  EXPECT_EQ(h.version_major, 1);
  EXPECT_EQ(h.version_minor, 0);
  EXPECT_EQ(h.header_size, 128u);
  EXPECT_EQ(h.entry_size, 128u);
  EXPECT_EQ(h.required_features, uint64_t(pack::kFeatureZstd));
  EXPECT_EQ(h.section_count, 7u);
  EXPECT_LT(h.file_size, 16384u) << "the golden pack stays small";
  std::vector<std::string> kinds;
  for (const auto& e : reader_->sections()) kinds.push_back(fourcc_string(e.kind));
  EXPECT_EQ(kinds, (std::vector<std::string>{"META", "SVOL", "MASK", "TILE", "ATLS", "OBJS", "OTFN"}));
  EXPECT_TRUE(reader_->validate().ok());
  // The committed file itself never changes (regenerating it would change the MASK stream's UUID).
  const auto file = test::read_file(kGolden);
  EXPECT_EQ(xxhash64(file.data(), file.size()), 0xe27556000d9d702dull);
}

TEST_F(Golden, MetaJsonIsZstd) {
  const pack::SectionEntry* e = reader_->find(pack::kKindMeta);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->codec, pack::kCodecZstd);
  auto d = reader_->read(*e, true);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(d->data()), d->size()), std::string(g::kMetaJson));
}

TEST_F(Golden, VolumeBytes) {
  const pack::SectionEntry* e = reader_->find(pack::kKindVolume);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->element_type, pack::kElemU8);
  EXPECT_EQ(e->dims[0], 8u);
  EXPECT_EQ(e->dims[1], 6u);
  EXPECT_EQ(e->dims[2], 4u);
  EXPECT_EQ(e->spacing[0], 0.5f);
  EXPECT_EQ(e->spacing[1], 0.75f);
  EXPECT_EQ(e->spacing[2], 1.25f);
  const auto v = view(pack::kKindVolume);
  ASSERT_EQ(v.size(), 192u);
  int lo = 255, hi = 0;
  for (uint32_t z = 0; z < 4; ++z)
    for (uint32_t y = 0; y < 6; ++y)
      for (uint32_t x = 0; x < 8; ++x) {
        const int want = int((x * 7 + y * 13 + z * 29) % 251);
        ASSERT_EQ(std::to_integer<int>(v[x + 8 * (y + 6 * z)]), want);
        lo = std::min(lo, want), hi = std::max(hi, want);
      }
  EXPECT_EQ(e->value_range[0], float(lo));
  EXPECT_EQ(e->value_range[1], float(hi));
}

TEST_F(Golden, MaskIsAnOpenVdbStream) {
  const pack::SectionEntry* e = reader_->find(pack::kKindMask);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->element_type, pack::kElemBytes);
  EXPECT_EQ(e->dims[0], 8u);
  const auto v = view(pack::kKindMask);
  ASSERT_GT(v.size(), 16u);
  const unsigned char vdb_magic[8] = {0x20, 0x42, 0x44, 0x56, 0, 0, 0, 0};  // int64 0x56444220, "VDB "
  EXPECT_EQ(std::memcmp(v.data(), vdb_magic, 8), 0);
  // Extracted to a .vdb file, openvdb::io::File reads it: 144 active voxels, (5,0,1) = 2, (2,2,2) = 1
  // (checked once by hand; the format tests do not link OpenVDB).
  const std::string s(reinterpret_cast<const char*>(v.data()), v.size());
  EXPECT_NE(s.find("labels"), std::string::npos);
  EXPECT_NE(s.find("Tree_int32_5_4_3"), std::string::npos) << "an Int32Grid";
}

TEST_F(Golden, TilingBytesAndFaceValidity) {
  const pack::SectionEntry* e = reader_->find(pack::kKindTiling);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->params[pack::kTilingColours], 2u);
  EXPECT_EQ(e->params[pack::kTilingSeed], 1234u);
  const auto v = view(pack::kKindTiling);
  const int expected[18] = {0, 13, 0, 11, 2, 9, 0, 9, 2, 7, 8, 5, 4, 15, 12, 3, 10, 13};
  ASSERT_EQ(v.size(), 18u);
  for (size_t i = 0; i < 18; ++i) EXPECT_EQ(std::to_integer<int>(v[i]), expected[i]) << i;
  // SPEC.md's table (k = 2): -x +x -y +y -z +z per cube index.
  const int faces[16][6] = {{0, 0, 0, 0, 0, 0}, {0, 1, 0, 1, 0, 1}, {1, 0, 0, 0, 0, 1}, {1, 1, 0, 1, 0, 0},
                            {0, 1, 1, 0, 0, 0}, {0, 0, 1, 1, 0, 1}, {1, 1, 1, 0, 0, 1}, {1, 0, 1, 1, 0, 0},
                            {0, 0, 0, 1, 1, 0}, {0, 1, 0, 0, 1, 1}, {1, 0, 0, 1, 1, 1}, {1, 1, 0, 0, 1, 0},
                            {0, 1, 1, 1, 1, 0}, {0, 0, 1, 0, 1, 1}, {1, 1, 1, 1, 1, 1}, {1, 0, 1, 0, 1, 0}};
  auto cell = [&](int i, int j, int k) { return expected[i + 3 * (j + 3 * k)]; };
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const int* f = faces[cell(i, j, k)];
        EXPECT_TRUE(i == 2 || f[1] == faces[cell(i + 1, j, k)][0]) << i << "," << j << "," << k;
        EXPECT_TRUE(j == 2 || f[3] == faces[cell(i, j + 1, k)][2]) << i << "," << j << "," << k;
        EXPECT_TRUE(k == 1 || f[5] == faces[cell(i, j, k + 1)][4]) << i << "," << j << "," << k;
      }
  // The header's cube_faces() agrees with the table in SPEC.md.
  for (uint32_t c = 0; c < 16; ++c) {
    const pack::CubeFaces f = pack::cube_faces(c, 2);
    const int got[6] = {f.neg_x, f.pos_x, f.neg_y, f.pos_y, f.neg_z, f.pos_z};
    for (int s = 0; s < 6; ++s) EXPECT_EQ(got[s], faces[c][s]) << "cube " << c << " face " << s;
  }
}

TEST_F(Golden, AtlasTexels) {
  const pack::SectionEntry* e = reader_->find(pack::kKindAtlas);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->channels, 4);
  EXPECT_EQ(e->params[0], 2u);
  EXPECT_EQ(e->params[1], 2u);
  EXPECT_EQ(e->params[2], 2u);
  EXPECT_EQ(e->params[3], 1u);
  const auto v = view(pack::kKindAtlas);
  ASSERT_EQ(v.size(), 8u * 8 * 4 * 4);
  const uint32_t C[2] = {2, 1};
  for (uint32_t z = 0; z < 4; ++z)
    for (uint32_t y = 0; y < 8; ++y)
      for (uint32_t x = 0; x < 8; ++x) {
        const uint32_t m = z / 2, cube = x / 2 + 4 * (y / 2);  // S = 2, L = 1
        const uint32_t u = x % 2, w = y % 2, d = z % 2;
        const bool used = u < C[m] && w < C[m] && d < C[m];
        const int want[4] = {used ? int(cube * 16 + u) : 0, used ? int(m * 100 + w * 10 + d) : 0,
                             used ? int(255 - cube * 8 - m) : 0, used ? 255 : 0};
        for (int ch = 0; ch < 4; ++ch)
          ASSERT_EQ(std::to_integer<int>(v[4 * (x + 8 * (y + 8 * z)) + ch]), want[ch]) << x << "," << y << "," << z;
      }
}

TEST_F(Golden, ObjectsAndOpacity) {
  const auto v = view(pack::kKindObjects);
  ASSERT_EQ(v.size(), 320u);
  pack::ObjectParams o[2];
  std::memcpy(o, v.data(), sizeof(o));
  EXPECT_EQ(o[0].label, 1u);
  EXPECT_EQ(o[1].label, 2u);
  EXPECT_STREQ(o[0].name, "left");
  EXPECT_STREQ(o[1].name, "right");
  EXPECT_EQ(o[1].flags, 5u);
  EXPECT_EQ(o[1].render_scale, 3.0f);
  EXPECT_EQ(o[0].ambient, 0.25f);
  EXPECT_EQ(o[0].diffuse, 0.75f);
  EXPECT_EQ(o[1].opacity, 0.5f);
  EXPECT_EQ(o[1].silhouette_rgb[0], 0.1f);
  EXPECT_EQ(o[1].silhouette_strength, 0.5f);
  EXPECT_EQ(o[1].atlas_set, 1u);
  EXPECT_EQ(o[1].cube_size, 1u);
  EXPECT_EQ(o[1].opacity_tf, 1u);
  EXPECT_EQ(o[1].input_hash, 0x22u);
  const auto t = view(pack::kKindOpacity);
  ASSERT_EQ(t.size(), 16u * 4);
  for (uint32_t n = 0; n < 8; ++n) {
    float a, b;
    std::memcpy(&a, t.data() + 4 * n, 4);
    std::memcpy(&b, t.data() + 4 * (n + 8), 4);
    EXPECT_EQ(a, float(n) / 7.0f);
    EXPECT_EQ(b, n >= 4 ? 1.0f : 0.0f);
  }
}

TEST(GoldenFixtures, FutureVersionsAreRefusedOrRead) {
  auto major = PackReader::open(LIMNER_GOLDEN_DIR "/future_v2_0.limner");
  ASSERT_FALSE(major.ok());
  EXPECT_EQ(major.error().code, Errc::unsupported_version);
  auto feature = PackReader::open(LIMNER_GOLDEN_DIR "/future_feature.limner");
  ASSERT_FALSE(feature.ok());
  EXPECT_EQ(feature.error().code, Errc::unsupported_feature);
  EXPECT_EQ(PackReader::open(LIMNER_GOLDEN_DIR "/no_such.limner").error().code, Errc::io_error);
  EXPECT_EQ(PackReader::open(LIMNER_GOLDEN_DIR).error().code, Errc::io_error) << "a directory";
}

}  // namespace
}  // namespace limner

// Every section kind survives a write and a read, raw and zstd, in memory and on disk.
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "test_util.h"

namespace limner {
namespace {

using test::bytes_of;
using test::shape3;

struct Case {
  const char* name;
  uint32_t kind;
  SectionShape shape;
  std::vector<std::byte> bytes;
};

std::vector<std::byte> pattern(size_t n, uint32_t seed) {
  std::vector<std::byte> b(n);
  uint32_t s = seed * 2654435761u + 1;
  for (auto& v : b) {
    s = s * 1664525u + 1013904223u;
    v = std::byte(s >> 24);
  }
  return b;
}

template <class T>
std::vector<std::byte> as_vec(const std::vector<T>& v) {
  auto s = bytes_of(v);
  return {s.begin(), s.end()};
}

std::vector<Case> cases() {
  std::vector<Case> c;
  SectionShape meta;
  const std::string json = R"({"tool":"limner-bake","recipe":{"volume":"bonsai.nii.gz"}})";
  c.push_back({"meta", pack::kKindMeta, meta, as_vec(std::vector<char>(json.begin(), json.end()))});

  std::vector<uint8_t> u8(5 * 4 * 3);
  for (size_t i = 0; i < u8.size(); ++i) u8[i] = uint8_t(i);
  SectionShape v8 = shape3(pack::kElemU8, 5, 4, 3);
  v8.value_range[1] = 59;
  v8.spacing[2] = 2.5f;
  c.push_back({"volume_u8", pack::kKindVolume, v8, as_vec(u8)});

  std::vector<uint16_t> u16(6 * 5 * 4);
  for (size_t i = 0; i < u16.size(); ++i) u16[i] = uint16_t(i * 500);
  SectionShape v16 = shape3(pack::kElemU16, 6, 5, 4);
  v16.value_range[1] = 59500;
  c.push_back({"volume_u16", pack::kKindVolume, v16, as_vec(u16)});

  std::vector<float> f32(3 * 3 * 3);
  for (size_t i = 0; i < f32.size(); ++i) f32[i] = -1.0f + 0.25f * float(i);
  SectionShape vf = shape3(pack::kElemF32, 3, 3, 3);
  vf.value_range[0] = -1.0f, vf.value_range[1] = 5.5f;
  c.push_back({"volume_f32", pack::kKindVolume, vf, as_vec(f32)});

  SectionShape mask = shape3(pack::kElemBytes, 5, 4, 3);
  c.push_back({"mask", pack::kKindMask, mask, pattern(300, 1)});

  std::vector<uint8_t> tile(4 * 3 * 2);
  for (size_t i = 0; i < tile.size(); ++i) tile[i] = uint8_t(i % 16);
  SectionShape t = shape3(pack::kElemU8, 4, 3, 2);
  t.params[pack::kTilingColours] = 2;
  t.params[pack::kTilingSeed] = 7;
  c.push_back({"tiling_u8", pack::kKindTiling, t, as_vec(tile)});

  std::vector<uint16_t> tile16(3 * 3 * 3);
  for (size_t i = 0; i < tile16.size(); ++i) tile16[i] = uint16_t(i * 23 % 625);
  SectionShape t16 = shape3(pack::kElemU16, 3, 3, 3);
  t16.params[pack::kTilingColours] = 5;  // 625 cubes: u16
  c.push_back({"tiling_u16", pack::kKindTiling, t16, as_vec(tile16)});

  SectionShape atlas = shape3(pack::kElemU8, 8, 8, 6, 4);  // S = 2, M = 3, k = 2, L = 1
  atlas.params[pack::kAtlasSlotSize] = 2;
  atlas.params[pack::kAtlasSetCount] = 3;
  atlas.params[pack::kAtlasColours] = 2;
  atlas.params[pack::kAtlasLayersPerSet] = 1;
  c.push_back({"atlas", pack::kKindAtlas, atlas, pattern(8 * 8 * 6 * 4, 2)});

  std::vector<pack::ObjectParams> objs(3);
  std::memset(objs.data(), 0, objs.size() * sizeof(objs[0]));
  for (uint32_t i = 0; i < 3; ++i) {
    objs[i].label = i + 1;
    objs[i].opacity = 0.5f;
    std::snprintf(objs[i].name, sizeof(objs[i].name), "object %u", i);
  }
  SectionShape os;
  os.element_type = pack::kElemStruct;
  os.dims[0] = 3;
  c.push_back({"objects", pack::kKindObjects, os, as_vec(objs)});

  std::vector<float> tf(16 * 2);
  for (size_t i = 0; i < tf.size(); ++i) tf[i] = float(i % 16) / 15.0f;
  SectionShape o2;
  o2.element_type = pack::kElemF32;
  o2.rank = 2;
  o2.dims[0] = 16, o2.dims[1] = 2;
  c.push_back({"opacity_1d", pack::kKindOpacity, o2, as_vec(tf)});
  std::vector<float> tf2(8 * 4 * 2, 0.25f);
  SectionShape o3 = shape3(pack::kElemF32, 8, 4, 2);
  c.push_back({"opacity_2d", pack::kKindOpacity, o3, as_vec(tf2)});
  return c;
}

void expect_same_shape(const pack::SectionEntry& e, uint32_t kind, const SectionShape& s, size_t raw) {
  EXPECT_EQ(e.kind, kind);
  EXPECT_EQ(e.element_type, s.element_type);
  EXPECT_EQ(e.channels, s.channels);
  EXPECT_EQ(e.rank, s.rank);
  EXPECT_EQ(e.raw_size, raw);
  for (int i = 1; i < 4; ++i) EXPECT_EQ(e.dims[i], s.dims[i]);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(e.spacing[i], s.spacing[i]);
  EXPECT_EQ(e.value_range[0], s.value_range[0]);
  EXPECT_EQ(e.value_range[1], s.value_range[1]);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(e.params[i], s.params[i]);
  EXPECT_EQ(e.offset % 64, 0u);
}

class RoundTrip : public ::testing::TestWithParam<pack::Codec> {};

TEST_P(RoundTrip, EveryKindInMemory) {
  const pack::Codec codec = GetParam();
  const auto all = cases();
  PackWriter w;
  for (size_t i = 0; i < all.size(); ++i)
    ASSERT_TRUE(w.add(all[i].kind, uint32_t(i), all[i].shape, all[i].bytes, codec).ok()) << all[i].name;
  const std::vector<std::byte> file = w.finish_memory();
  auto r = PackReader::open_memory(file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->validate().ok()) << r->validate().error().message;
  // A MASK from this (1.2) writer holds per-object level sets: bit 2.
  EXPECT_EQ(r->header().required_features,
            (codec == pack::kCodecZstd ? uint64_t(pack::kFeatureZstd) : 0u) | uint64_t(pack::kFeatureObjectMasks));
  EXPECT_EQ(r->header().file_size, file.size());
  EXPECT_EQ(r->header().table_offset % 64, 0u);
  ASSERT_EQ(r->sections().size(), all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    SCOPED_TRACE(all[i].name);
    const pack::SectionEntry* e = r->find(all[i].kind, uint32_t(i));
    ASSERT_NE(e, nullptr);
    expect_same_shape(*e, all[i].kind, all[i].shape, all[i].bytes.size());
    EXPECT_EQ(e->codec, codec);
    auto data = r->read(*e, true);
    ASSERT_TRUE(data.ok()) << data.error().message;
    ASSERT_EQ(data->size(), all[i].bytes.size());
    EXPECT_EQ(std::memcmp(data->data(), all[i].bytes.data(), data->size()), 0);
    EXPECT_EQ(data->is_view(), codec == pack::kCodecNone);
    auto view = r->raw_view(*e);
    if (codec == pack::kCodecNone) {
      ASSERT_TRUE(view.ok());
      EXPECT_EQ(view->data(), file.data() + e->offset);  // zero copy
      EXPECT_EQ(reinterpret_cast<uintptr_t>(view->data()) % 16, 0u);
    } else {
      ASSERT_FALSE(view.ok());
      EXPECT_EQ(view.error().code, Errc::invalid_argument);
      EXPECT_LE(e->stored_size, e->raw_size + 64);
    }
  }
}

TEST_P(RoundTrip, EveryKindOnDiskBothWriters) {
  const pack::Codec codec = GetParam();
  const auto all = cases();
  const auto dir = std::filesystem::temp_directory_path() / ("limner_rt_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string a = (dir / "a.limner").string(), b = (dir / "b.limner").string();
  PackWriter w;
  auto s = PackStreamWriter::create(b);
  ASSERT_TRUE(s.ok());
  for (size_t i = 0; i < all.size(); ++i) {  // kinds repeat in cases(): each gets its own id
    ASSERT_TRUE(w.add(all[i].kind, uint32_t(i), all[i].shape, all[i].bytes, codec).ok());
    ASSERT_TRUE(s->add(all[i].kind, uint32_t(i), all[i].shape, all[i].bytes, codec).ok());
  }
  ASSERT_TRUE(w.write_file(a).ok());
  ASSERT_TRUE(s->commit().ok());
  EXPECT_EQ(test::read_file(a), w.finish_memory());
  // PackWriter: the table right after the header, the sections in stream order behind it.
  // PackStreamWriter: the sections as they came, the table last. The same sections either way.
  auto r = PackReader::open(a, ReaderOptions{.verify_checksums = true});
  auto rs = PackReader::open(b, ReaderOptions{.verify_checksums = true});
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(rs.ok()) << rs.error().message;
  EXPECT_EQ(r->path(), a);
  EXPECT_TRUE(r->validate().ok());
  EXPECT_TRUE(rs->validate().ok());
  EXPECT_EQ(r->header().table_offset, sizeof(pack::FileHeader));
  EXPECT_GT(rs->header().table_offset, rs->sections().back().offset);
  uint64_t previous_offset = 0;
  uint32_t previous_rank = 0;
  for (const auto& kind : pack::kStreamOrder)
    for (const auto& e : r->sections())
      if (e.kind == kind) {
        EXPECT_GE(e.offset, previous_offset) << fourcc_string(e.kind) << " id " << e.id << " is out of stream order";
        EXPECT_GE(pack::stream_rank(e.kind), previous_rank);
        previous_offset = e.offset, previous_rank = pack::stream_rank(e.kind);
      }
  for (size_t i = 0; i < all.size(); ++i) {
    for (const PackReader* reader : {&*r, &*rs}) {
      const pack::SectionEntry* e = reader->find(all[i].kind, uint32_t(i));
      ASSERT_NE(e, nullptr);
      EXPECT_EQ(e->checksum, r->sections()[i].checksum) << all[i].name;
      auto data = reader->read(*e);
      ASSERT_TRUE(data.ok());
      ASSERT_EQ(data->size(), all[i].bytes.size());
      EXPECT_EQ(std::memcmp(data->data(), all[i].bytes.data(), data->size()), 0) << all[i].name;
    }
  }
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Codecs, RoundTrip, ::testing::Values(pack::kCodecNone, pack::kCodecZstd),
                         [](const auto& info) { return info.param == pack::kCodecNone ? "raw" : "zstd"; });

TEST(Reader, ViewsOutliveCopiesAndStayValidWhileTheReaderLives) {
  const auto file = test::small_pack();
  auto r = PackReader::open_memory(file);
  ASSERT_TRUE(r.ok());
  SectionData meta = r->read(*r->find(pack::kKindMeta)).value();
  SectionData copy = meta;  // owned buffer: the copy must point at its own bytes
  meta = SectionData();
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(copy.data()), copy.size()), R"({"tool":"test"})");
  SectionData vol = r->read(*r->find(pack::kKindVolume)).value();
  PackReader moved = std::move(r).value();
  EXPECT_EQ(vol.as<uint8_t>()[5], 15);
  EXPECT_EQ(moved.find_all(pack::kKindVolume).size(), 1u);
  EXPECT_EQ(moved.find(pack::kKindAtlas), nullptr);
}

TEST(Writer, RefusesInconsistentSections) {
  PackWriter w;
  std::vector<uint8_t> v(10);
  EXPECT_EQ(w.add(pack::kKindVolume, 0, shape3(pack::kElemU8, 3, 3, 1), bytes_of(v)).error().code,
            Errc::invalid_argument);
  EXPECT_EQ(w.add(pack::kKindVolume, 0, shape3(pack::kElemU16, 5, 1, 1), bytes_of(v), pack::Codec(7)).error().code,
            Errc::invalid_argument);
  SectionShape bad_rank = shape3(pack::kElemU8, 10, 1, 1);
  bad_rank.rank = 5;
  EXPECT_EQ(w.add(pack::kKindVolume, 0, bad_rank, bytes_of(v)).error().code, Errc::invalid_argument);
  SectionShape tile = shape3(pack::kElemU16, 5, 1, 1);  // k = 2 must be u8
  tile.params[pack::kTilingColours] = 2;
  EXPECT_EQ(w.add(pack::kKindTiling, 0, tile, bytes_of(v)).error().code, Errc::invalid_argument);
  ASSERT_TRUE(w.add(pack::kKindVolume, 0, shape3(pack::kElemU8, 5, 2, 1), bytes_of(v)).ok());
  EXPECT_EQ(w.add(pack::kKindVolume, 0, shape3(pack::kElemU8, 5, 2, 1), bytes_of(v)).error().code,
            Errc::invalid_argument)
      << "(kind, id) must be unique";
}

// A section of megabytes is compressed on several threads: it reads back exactly, and writing it
// again gives the same bytes.
TEST(Writer, LargeZstdSectionsReadBackAndWriteTheSameBytes) {
  std::vector<uint8_t> v(size_t(12) << 20);  // over the threaded size
  uint32_t x = 12345;
  for (size_t i = 0; i < v.size(); ++i) x = x * 1664525u + 1013904223u, v[i] = uint8_t((x >> 28) + i / 4096 % 7);
  auto write = [&] {
    PackWriter w;
    EXPECT_TRUE(w.add(pack::kKindVolume, 0, shape3(pack::kElemU8, 4096, 1024, 3), bytes_of(v), pack::kCodecZstd).ok());
    return w.finish_memory();
  };
  const auto a = write(), b = write();
  EXPECT_EQ(a, b);
  auto r = PackReader::open_memory(a);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto* e = r->find(pack::kKindVolume);
  EXPECT_LT(e->stored_size, v.size() * 7 / 10);  // 4 random bits a byte: compressed toward half
  auto back = r->read(*e);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), v.size());
  EXPECT_EQ(std::memcmp(back->data(), v.data(), v.size()), 0);
}

TEST(Writer, EmptyPackIsValid) {
  PackWriter w;
  const auto file = w.finish_memory();
  EXPECT_EQ(file.size(), 128u);
  auto r = PackReader::open_memory(file);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->validate().ok());
  EXPECT_TRUE(r->sections().empty());
}

TEST(StreamWriter, PiecewiseSectionsAndSparseZeros) {
  const auto dir = std::filesystem::temp_directory_path() / ("limner_sw_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "s.limner").string();
  auto s = PackStreamWriter::create(path);
  ASSERT_TRUE(s.ok());
  const uint32_t n = 256 * 1024;
  SectionShape shape = shape3(pack::kElemU8, 1024, 256, 1);
  shape.value_range[1] = 9;
  ASSERT_TRUE(s->begin(pack::kKindVolume, 0, shape, n).ok());
  EXPECT_FALSE(s->add(pack::kKindMeta, 0, SectionShape{}, {}).ok()) << "add while a section is open";
  std::vector<std::byte> zeros(n / 2), tail(n / 2, std::byte{9});
  ASSERT_TRUE(s->append(zeros).ok());
  EXPECT_FALSE(s->end().ok()) << "ended short";
  ASSERT_TRUE(s->append(tail).ok());
  EXPECT_FALSE(s->append(tail).ok()) << "appended past the size begun";
  ASSERT_TRUE(s->end().ok());
  ASSERT_TRUE(s->commit().ok());
  auto r = PackReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->validate().ok());
  auto data = r->read(*r->find(pack::kKindVolume)).value();
  EXPECT_EQ(data.as<uint8_t>()[0], 0);
  EXPECT_EQ(data.as<uint8_t>()[n - 1], 9);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace limner

// The per-voxel sections streamed into their textures a slab at a time (runtime/src/voxel_slabs.h):
// slabs put together are the section, and a fault deep in a section is refused at its own byte.
#include <cstring>
#include <functional>
#include <string>

#include "gl_env.h"
#include "limner/pack.h"
#include "limner/pack_gpu.h"
#include "voxel_slabs.h"

namespace limner::test {
namespace {

std::span<const std::byte> bytes(const auto& v) { return std::as_bytes(std::span(v)); }

// A segmented u8 volume of `dims` with one object (label 1) in the slab z >= dims[2] / 2.
std::vector<std::byte> two_slab_pack(const std::array<uint32_t, 3>& dims) {
  const size_t n = size_t(dims[0]) * dims[1] * dims[2];
  std::vector<uint8_t> volume(n, 20), labels(n, 0);
  for (size_t i = n / 2; i < n; ++i) volume[i] = 200, labels[i] = 1;
  PackWriter w;
  SectionShape vol;
  vol.element_type = pack::kElemU8, vol.rank = 3;
  for (int a = 0; a < 3; ++a) vol.dims[a] = dims[size_t(a)];
  vol.value_range[0] = 0, vol.value_range[1] = 255;
  vol.params[pack::kVolumeGradients] = pack::kGradientsDerived;
  EXPECT_TRUE(w.add(pack::kKindVolume, 0, vol, bytes(volume), pack::kCodecZstd).ok());
  const StoredVolume stored{dims, {1, 1, 1}, pack::kElemU8, 0, 255, bytes(volume)};
  EXPECT_TRUE(add_gpu_sections(w, stored, labels, pack::kCodecZstd, pack::kGradientsDerived).ok());
  pack::ObjectParams o{};
  o.label = 1, o.flags = pack::kObjectVisible, o.render_scale = 1, o.ambient = 1, o.opacity = 1;
  std::snprintf(o.name, sizeof o.name, "half");
  SectionShape objs;
  objs.element_type = pack::kElemStruct, objs.dims[0] = 1;
  EXPECT_TRUE(w.add(pack::kKindObjects, 0, objs, std::as_bytes(std::span(&o, 1))).ok());
  return w.finish_memory();
}

// `pack` with the payload of `kind` changed by `edit` (and its checksum made to match).
std::vector<std::byte> with_payload(const std::vector<std::byte>& pack, uint32_t kind,
                                    const std::function<void(std::vector<uint8_t>&)>& edit) {
  auto r = PackReader::open_memory(pack);
  EXPECT_TRUE(r.ok());
  PackWriter w;
  for (const auto& e : r->sections()) {
    if (e.kind != kind) {
      EXPECT_TRUE(w.add_stored(e, r->stored_view(e).value()).ok());
      continue;
    }
    auto data = r->read(e).value();
    std::vector<uint8_t> payload(data.as<uint8_t>().begin(), data.as<uint8_t>().end());
    edit(payload);
    SectionShape s;
    s.element_type = e.element_type, s.channels = e.channels, s.rank = e.rank;
    std::memcpy(s.dims, e.dims, sizeof s.dims), std::memcpy(s.spacing, e.spacing, sizeof s.spacing);
    std::memcpy(s.value_range, e.value_range, sizeof s.value_range), std::memcpy(s.params, e.params, sizeof s.params);
    EXPECT_TRUE(w.add(e.kind, e.id, s, bytes(payload), pack::Codec(e.codec)).ok());
  }
  return w.finish_memory();
}

std::string create_error(const std::vector<std::byte>& pack) {
  limner_pack* p = nullptr;
  EXPECT_EQ(limner_pack_open_memory(pack.data(), pack.size(), &p), LIMNER_OK);
  gl_context(8, 8);
  limner_renderer* r = nullptr;
  const limner_status st = limner_renderer_create(p, nullptr, &r);
  const std::string message = st == LIMNER_OK ? "" : limner_last_error();
  limner_renderer_destroy(r);
  limner_pack_close(p);
  return message;
}

constexpr std::array<uint32_t, 3> kDims{512, 256, 320};  // 40 MiB of labels: streamed, in 20 slabs

TEST(SlabReader, SlabsPutTogetherAreTheSection) {
  const auto pack = two_slab_pack({40, 30, 25});
  auto r = PackReader::open_memory(pack);
  ASSERT_TRUE(r.ok());
  for (uint32_t kind : {pack::kKindVolume, pack::kKindLabels}) {
    const auto* e = r->find(kind);
    ASSERT_NE(e, nullptr);
    // Streamed (7 layers a slab, then 4), and decoded whole (one slab) as small sections are.
    for (const uint64_t whole_up_to : {uint64_t(0), rt::SlabReader::kWholeUpTo}) {
      auto slabs = rt::SlabReader::open(*r, *e, {40, 30, 25}, 1, 40 * 30 * 7, whole_up_to);
      ASSERT_TRUE(slabs.ok()) << slabs.error().message;
      EXPECT_EQ(slabs->layers_per_slab(), whole_up_to == 0 ? 7u : 25u);
      std::vector<std::byte> joined, buffer;
      while (!slabs->done()) {
        auto s = slabs->next(slabs->layers_per_slab(), buffer);
        ASSERT_TRUE(s.ok()) << s.error().message;
        joined.insert(joined.end(), s->begin(), s->end());
      }
      const auto whole = r->read(*e).value();
      ASSERT_EQ(joined.size(), whole.size());
      EXPECT_EQ(std::memcmp(joined.data(), whole.data(), whole.size()), 0) << fourcc_string(kind);
    }
  }
}

TEST(StreamedUpload, ALabelOfNoObjectDeepInAStreamedSectionIsRefusedAtItsByte) {
  const auto good = two_slab_pack(kDims);
  EXPECT_EQ(create_error(good), "");
  const size_t at = size_t(kDims[0]) * kDims[1] * (kDims[2] - 3) + 12345;  // in the last slabs
  const auto bad = with_payload(good, pack::kKindLabels, [&](std::vector<uint8_t>& p) { p[at] = 7; });
  EXPECT_NE(create_error(bad).find("LABL section: byte " + std::to_string(at) + " names object 7 of 1"),
            std::string::npos)
      << create_error(bad);
}

TEST(StreamedUpload, ADamagedFrameIsRefusedNamingTheSection) {
  const auto good = two_slab_pack(kDims);
  auto r = PackReader::open_memory(good);
  ASSERT_TRUE(r.ok());
  const pack::SectionEntry svol = *r->find(pack::kKindVolume);
  // A stream over a frame whose raw_size disagrees is refused before anything is read.
  pack::SectionEntry wrong = svol;
  wrong.raw_size += 1;
  auto s = r->stream(wrong);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("raw_size"), std::string::npos) << s.error().message;
  // Asking for more than remains is refused; reading it all in odd pieces gives read()'s bytes.
  auto whole = r->read(svol).value();
  auto stream = r->stream(svol).value();
  std::vector<std::byte> piece(999983), joined;
  EXPECT_TRUE(stream.read(std::span(piece.data(), 0)).ok());  // nothing asked, nothing read
  while (stream.remaining() > 0) {
    const size_t n = size_t(std::min<uint64_t>(piece.size(), stream.remaining()));
    ASSERT_TRUE(stream.read(std::span(piece.data(), n)).ok());
    joined.insert(joined.end(), piece.begin(), piece.begin() + std::ptrdiff_t(n));
  }
  EXPECT_EQ(joined.size(), whole.size());
  EXPECT_EQ(std::memcmp(joined.data(), whole.data(), whole.size()), 0);
  EXPECT_EQ(stream.read(std::span(piece.data(), 1)).error().code, Errc::invalid_argument);
}

}  // namespace
}  // namespace limner::test

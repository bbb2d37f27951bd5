// Writes the seed packs of the section-view fuzzer (format/fuzz/corpus/views_*.limner): small
// packs with every section a view reads, raw and zstd, a 1.1 pack with 192-byte OBJS records and
// a BNDY pack. Built by hand only: cmake --build build/release --target make_fuzz_seeds, then
//   build/release/tests/format/make_fuzz_seeds format/fuzz/corpus
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "limner/pack.h"

namespace {

using namespace limner;

template <class T>
std::span<const std::byte> bytes_of(const std::vector<T>& v) {
  return std::as_bytes(std::span(v));
}

SectionShape shape3(uint8_t type, uint32_t x, uint32_t y, uint32_t z, uint8_t channels = 1) {
  SectionShape s;
  s.element_type = type, s.channels = channels, s.rank = 3;
  s.dims[0] = x, s.dims[1] = y, s.dims[2] = z;
  return s;
}

void check(const Status& s) {
  if (!s) {
    std::fprintf(stderr, "make_fuzz_seeds: %s\n", s.error().message.c_str());
    std::exit(1);
  }
}

// SVOL 4x3x2, OBJS (2 objects, one with cubes), ATLS (S = 4, k = 2, C = 3), TILE 2x2x1, OTFN.
std::vector<std::byte> full_pack(pack::Codec codec, uint32_t record = 160, uint16_t minor = pack::kVersionMinor) {
  PackWriter w;
  std::vector<uint8_t> vol(24);
  for (size_t i = 0; i < vol.size(); ++i) vol[i] = uint8_t(i * 3);
  SectionShape vs = shape3(pack::kElemU8, 4, 3, 2);
  vs.value_range[1] = 69;
  check(w.add(pack::kKindVolume, 0, vs, bytes_of(vol), codec));
  std::vector<std::byte> objs(2 * record, std::byte{0xA5});
  for (uint32_t i = 0; i < 2; ++i) {
    pack::ObjectParams o{};
    o.label = i + 1;
    o.flags = pack::kObjectVisible | (i == 0 ? uint32_t(pack::kObjectHasCubes) : 0u);
    std::snprintf(o.name, sizeof o.name, "object %u", i);
    o.render_scale = 2, o.ambient = 0.3f, o.diffuse = 0.7f, o.opacity = 1, o.cube_size = 3, o.opacity_tf = i;
    std::memcpy(objs.data() + i * record, &o, sizeof o);
  }
  SectionShape os;
  os.element_type = pack::kElemStruct, os.dims[0] = 2;
  check(w.add(pack::kKindObjects, 0, os, objs, codec));
  std::vector<uint8_t> atlas(16 * 16 * 4 * 4, 0);
  for (uint32_t c = 0; c < 16; ++c)
    for (uint32_t z = 0; z < 3; ++z)
      for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t x = 0; x < 3; ++x) {
          const pack::AtlasSlot s = pack::atlas_slot(0, c, 4, 1);
          uint8_t* t = &atlas[(((s.z + z) * 16 + s.y + y) * 16 + s.x + x) * 4];
          t[0] = uint8_t(c * 15), t[1] = uint8_t(x * 80), t[2] = uint8_t(z * 80), t[3] = 255;
        }
  SectionShape as = shape3(pack::kElemU8, 16, 16, 4, 4);
  as.params[pack::kAtlasSlotSize] = 4, as.params[pack::kAtlasSetCount] = 1;
  as.params[pack::kAtlasColours] = 2, as.params[pack::kAtlasLayersPerSet] = 1;
  check(w.add(pack::kKindAtlas, 0, as, bytes_of(atlas), codec));
  const std::vector<uint8_t> tile = {0, 1, 2, 4};
  SectionShape ts = shape3(pack::kElemU8, 2, 2, 1);
  ts.params[pack::kTilingColours] = 2;
  check(w.add(pack::kKindTiling, 0, ts, bytes_of(tile), codec));
  std::vector<float> tf(2 * 8);
  for (size_t i = 0; i < tf.size(); ++i) tf[i] = float(i % 8) / 7;
  SectionShape fs;
  fs.element_type = pack::kElemF32, fs.rank = 2, fs.dims[0] = 8, fs.dims[1] = 2;
  check(w.add(pack::kKindOpacity, 0, fs, bytes_of(tf), codec));
  auto b = w.finish_memory();
  pack::FileHeader h;
  std::memcpy(&h, b.data(), sizeof h);
  h.version_minor = minor;
  h.header_checksum = xxhash64(&h, offsetof(pack::FileHeader, header_checksum));
  std::memcpy(b.data(), &h, sizeof h);
  return b;
}

// SVOL, MASK (not parsed), OBJS and a 4x3x2 BNDY.
std::vector<std::byte> boundary_pack() {
  PackWriter w;
  SectionShape vol = shape3(pack::kElemU8, 4, 3, 2);
  vol.value_range[1] = 255;
  check(w.add(pack::kKindVolume, 0, vol, bytes_of(std::vector<uint8_t>(24, 7))));
  check(w.add(pack::kKindMask, 0, shape3(pack::kElemBytes, 4, 3, 2), bytes_of(std::vector<uint8_t>(16, 0))));
  std::vector<pack::ObjectParams> objects(2);
  std::memset(objects.data(), 0, sizeof(pack::ObjectParams) * 2);
  objects[0].label = 1, objects[1].label = 2;
  SectionShape os;
  os.element_type = pack::kElemStruct, os.dims[0] = 2;
  check(w.add(pack::kKindObjects, 0, os, bytes_of(objects)));
  std::vector<pack::BoundaryTexel> t(24);
  for (uint32_t i = 0; i < 24; ++i) {
    const uint32_t x = i % 4;
    t[i] = {uint8_t(x < 2 ? 1 : 2), uint8_t((x == 1 ? pack::kBoundaryMixed : 0) | (x == 0 || x == 3 ? 100 : 20))};
  }
  SectionShape bs = shape3(pack::kElemU8, 4, 3, 2, 2);
  bs.value_range[1] = 2;
  check(w.add(pack::kKindBoundary, 0, bs, bytes_of(t), pack::kCodecZstd));
  return w.finish_memory();
}

void write(const std::string& path, const std::vector<std::byte>& bytes) {
  auto r = PackReader::open_memory(bytes);
  if (!r || !r->validate()) {
    std::fprintf(stderr, "make_fuzz_seeds: %s is not sound\n", path.c_str());
    std::exit(1);
  }
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "make_fuzz_seeds: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fuzz_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  write(dir + "/views_raw.limner", full_pack(pack::kCodecNone));
  write(dir + "/views_zstd.limner", full_pack(pack::kCodecZstd));
  write(dir + "/views_objs_stride_192_v1_1.limner", full_pack(pack::kCodecNone, 192, 1));
  write(dir + "/views_boundary.limner", boundary_pack());
  return 0;
}

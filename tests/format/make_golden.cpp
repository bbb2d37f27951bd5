// Writes the golden pack of format 1.0 and the future-version fixtures into a directory:
//   golden_v1_0.limner         every section kind (META zstd, the rest raw), a real OpenVDB mask
//   future_v1_1.limner         a newer minor: larger header and entries, an unknown section kind
//   future_v2_0.limner         a newer major
//   future_feature.limner      an unknown required feature bit
// Run once by hand (`make_golden tests/golden`) and commit the output; CTest never runs it.
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "golden_content.h"
#include "limner/pack.h"
#include "reseal.h"

using namespace limner;
using limner::test::reseal;
namespace g = limner::golden;

namespace {

template <class T>
std::span<const std::byte> bytes_of(const std::vector<T>& v) {
  return std::as_bytes(std::span(v));
}

std::vector<std::byte> mask_stream() {
  openvdb::initialize();
  auto grid = openvdb::Int32Grid::create(0);
  grid->setName("labels");
  grid->setTransform(openvdb::math::Transform::createLinearTransform(1.0));
  auto acc = grid->getAccessor();
  for (uint32_t z = 0; z < g::kVolZ; ++z)
    for (uint32_t y = 0; y < g::kVolY; ++y)
      for (uint32_t x = 0; x < g::kVolX; ++x)
        if (int32_t l = g::mask_label(x, y, z)) acc.setValue(openvdb::Coord(int(x), int(y), int(z)), l);
  std::ostringstream os(std::ios_base::binary);
  openvdb::io::Stream(os).write(openvdb::GridCPtrVec{grid});
  const std::string s = os.str();
  std::vector<std::byte> out(s.size());
  std::memcpy(out.data(), s.data(), s.size());
  return out;
}

std::vector<uint8_t> tiling() {
  std::vector<uint8_t> t(g::kTileX * g::kTileY * g::kTileZ);
  auto at = [&](uint32_t i, uint32_t j, uint32_t k) -> uint8_t& { return t[i + g::kTileX * (j + g::kTileY * k)]; };
  for (uint32_t k = 0; k < g::kTileZ; ++k)
    for (uint32_t j = 0; j < g::kTileY; ++j)
      for (uint32_t i = 0; i < g::kTileX; ++i) {
        const uint32_t a = i > 0 ? pack::cube_faces(at(i - 1, j, k)).pos_x : (j + k) % 2;
        const uint32_t b = j > 0 ? pack::cube_faces(at(i, j - 1, k)).pos_y : (i + k) % 2;
        const uint32_t c = k > 0 ? pack::cube_faces(at(i, j, k - 1)).pos_z : (i + j) % 2;
        at(i, j, k) = uint8_t(pack::cube_index(a, b, c, (i + j + k) % 2));
      }
  return t;
}

std::vector<uint8_t> atlas() {
  const uint32_t w = 4 * g::kSlot, d = g::kSets * g::kSlot;
  std::vector<uint8_t> a(size_t(w) * w * d * 4, 0);
  for (uint32_t m = 0; m < g::kSets; ++m)
    for (uint32_t c = 0; c < 16; ++c) {
      const pack::AtlasSlot s = pack::atlas_slot(m, c, g::kSlot, 1);
      const uint32_t cs = g::kCubeSize[m];
      for (uint32_t ww = 0; ww < cs; ++ww)
        for (uint32_t v = 0; v < cs; ++v)
          for (uint32_t u = 0; u < cs; ++u)
            for (uint32_t ch = 0; ch < 4; ++ch)
              a[4 * ((s.x + u) + w * ((s.y + v) + w * (s.z + ww))) + ch] = g::atlas_channel(m, c, u, v, ww, ch);
    }
  return a;
}

std::vector<pack::ObjectParams> objects() {
  std::vector<pack::ObjectParams> o(2);
  std::memset(o.data(), 0, o.size() * sizeof(o[0]));
  const char* names[2] = {"left", "right"};
  for (uint32_t i = 0; i < 2; ++i) {
    o[i].label = i + 1;
    o[i].flags = pack::kObjectVisible | pack::kObjectHasCubes;
    std::snprintf(o[i].name, sizeof(o[i].name), "%s", names[i]);
    o[i].render_scale = 2.0f + float(i);
    o[i].ambient = 0.25f;
    o[i].diffuse = 0.75f;
    o[i].opacity = 1.0f - 0.5f * float(i);
    o[i].silhouette_rgb[0] = 0.1f * float(i);
    o[i].silhouette_strength = 0.5f;
    o[i].atlas_set = i;
    o[i].cube_size = g::kCubeSize[i];
    o[i].opacity_tf = i;
    o[i].input_hash = 0x11ull * (i + 1);
  }
  return o;
}

bool write(const std::string& path, const std::vector<std::byte>& b) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  return bool(f);
}

// A 1.1 pack as a newer writer might make it: 192-byte header, 160-byte entries, a kind 'FUTR'
// with a new element type, followed by the golden volume.
std::vector<std::byte> future_minor(const PackReader& golden) {
  const pack::SectionEntry* vol = golden.find(pack::kKindVolume);
  const auto vol_bytes = golden.raw_view(*vol).value();
  const std::string futr = "payload of a section kind from format 1.1";
  const uint32_t header_size = 192, entry_size = 160;
  std::vector<std::byte> b(header_size, std::byte{0});
  std::vector<pack::SectionEntry> e(2);
  std::memset(e.data(), 0, e.size() * sizeof(e[0]));
  e[0].kind = pack::fourcc('F', 'U', 'T', 'R');
  e[0].element_type = 42;
  e[0].channels = 1;
  e[0].rank = 1;
  e[0].dims[0] = uint32_t(futr.size());
  for (int i = 1; i < 4; ++i) e[0].dims[i] = 1;
  e[0].offset = header_size;
  e[0].stored_size = e[0].raw_size = futr.size();
  e[0].checksum = xxhash64(futr.data(), futr.size());
  b.resize(header_size + futr.size());
  std::memcpy(b.data() + header_size, futr.data(), futr.size());
  e[1] = *vol;
  e[1].offset = (b.size() + 63) / 64 * 64;
  b.resize(e[1].offset, std::byte{0});
  b.insert(b.end(), vol_bytes.begin(), vol_bytes.end());
  const uint64_t table_offset = (b.size() + 63) / 64 * 64;
  b.resize(table_offset + 2 * entry_size, std::byte{0});
  for (size_t i = 0; i < 2; ++i) {
    std::memcpy(b.data() + table_offset + i * entry_size, &e[i], sizeof(e[i]));
    std::memset(b.data() + table_offset + i * entry_size + sizeof(e[i]), 0x5A, entry_size - sizeof(e[i]));
  }
  pack::FileHeader h = golden.header();
  h.version_minor = 1;
  h.header_size = header_size;
  h.entry_size = entry_size;
  h.file_size = b.size();
  h.table_offset = table_offset;
  h.section_count = 2;
  h.required_features = 0;
  h.optional_features = 1ull << 7;  // an optional feature this reader does not know
  std::memcpy(b.data(), &h, sizeof(h));
  std::memset(b.data() + 128, 0x77, header_size - 128);  // header fields added by 1.1
  reseal(b);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_golden OUTPUT_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  PackWriter w;
  auto check = [](Status s) {
    if (!s) {
      std::fprintf(stderr, "make_golden: %s\n", s.error().message.c_str());
      std::exit(1);
    }
  };
  check(w.add_json(pack::kKindMeta, 0, g::kMetaJson, pack::kCodecZstd));

  std::vector<uint8_t> vol(g::kVolX * g::kVolY * g::kVolZ);
  uint8_t lo = 255, hi = 0;
  for (uint32_t z = 0; z < g::kVolZ; ++z)
    for (uint32_t y = 0; y < g::kVolY; ++y)
      for (uint32_t x = 0; x < g::kVolX; ++x) {
        const uint8_t v = g::volume_value(x, y, z);
        vol[x + g::kVolX * (y + g::kVolY * z)] = v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  SectionShape vs;
  vs.element_type = pack::kElemU8;
  vs.rank = 3;
  vs.dims[0] = g::kVolX, vs.dims[1] = g::kVolY, vs.dims[2] = g::kVolZ;
  for (int i = 0; i < 3; ++i) vs.spacing[i] = g::kSpacing[i];
  vs.value_range[0] = lo, vs.value_range[1] = hi;
  check(w.add(pack::kKindVolume, 0, vs, bytes_of(vol)));

  SectionShape ms = vs;
  ms.element_type = pack::kElemBytes;
  ms.value_range[0] = 0, ms.value_range[1] = 2;
  check(w.add(pack::kKindMask, 0, ms, mask_stream()));

  SectionShape ts;
  ts.element_type = pack::kElemU8;
  ts.rank = 3;
  ts.dims[0] = g::kTileX, ts.dims[1] = g::kTileY, ts.dims[2] = g::kTileZ;
  ts.params[pack::kTilingColours] = 2;
  ts.params[pack::kTilingSeed] = g::kTileSeed;
  check(w.add(pack::kKindTiling, 0, ts, bytes_of(tiling())));

  SectionShape as;
  as.element_type = pack::kElemU8;
  as.channels = 4;
  as.rank = 3;
  as.dims[0] = as.dims[1] = 4 * g::kSlot, as.dims[2] = g::kSets * g::kSlot;
  as.params[pack::kAtlasSlotSize] = g::kSlot;
  as.params[pack::kAtlasSetCount] = g::kSets;
  as.params[pack::kAtlasColours] = 2;
  as.params[pack::kAtlasLayersPerSet] = 1;
  check(w.add(pack::kKindAtlas, 0, as, bytes_of(atlas())));

  SectionShape os;
  os.element_type = pack::kElemStruct;
  os.dims[0] = 2;
  check(w.add(pack::kKindObjects, 0, os, bytes_of(objects())));

  std::vector<float> tf(g::kTfEntries * g::kTfTables);
  for (uint32_t t = 0; t < g::kTfTables; ++t)
    for (uint32_t n = 0; n < g::kTfEntries; ++n) tf[n + g::kTfEntries * t] = g::opacity_value(n, t);
  SectionShape fs;
  fs.element_type = pack::kElemF32;
  fs.rank = 2;
  fs.dims[0] = g::kTfEntries, fs.dims[1] = g::kTfTables;
  fs.value_range[1] = 1;
  check(w.add(pack::kKindOpacity, 0, fs, bytes_of(tf)));

  check(w.write_file(dir + "/golden_v1_0.limner"));
  std::vector<std::byte> golden = w.finish_memory();
  auto reader = PackReader::open_memory(golden);
  if (!reader || !reader->validate()) {
    std::fprintf(stderr, "make_golden: the golden pack does not validate\n");
    return 1;
  }
  std::vector<std::byte> major = golden;
  pack::FileHeader h;
  std::memcpy(&h, major.data(), sizeof(h));
  h.version_major = 2;
  std::memcpy(major.data(), &h, sizeof(h));
  reseal(major);
  std::vector<std::byte> feature = golden;
  std::memcpy(&h, feature.data(), sizeof(h));
  h.required_features |= 1ull << 40;  // far above the bits defined so far
  std::memcpy(feature.data(), &h, sizeof(h));
  reseal(feature);
  if (!write(dir + "/future_v2_0.limner", major) || !write(dir + "/future_feature.limner", feature) ||
      !write(dir + "/future_v1_1.limner", future_minor(*reader))) {
    std::fprintf(stderr, "make_golden: cannot write the fixtures\n");
    return 1;
  }
  std::printf("wrote %s/golden_v1_0.limner (%zu bytes) and the future fixtures\n", dir.c_str(), golden.size());
  return 0;
}

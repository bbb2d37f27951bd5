#include "fixture.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "limner/pack.h"
#include "limner/pack_gpu.h"

namespace limner::test {
namespace {

template <class T>
std::span<const std::byte> bytes_of(const std::vector<T>& v) {
  return {reinterpret_cast<const std::byte*>(v.data()), v.size() * sizeof(T)};
}

void must(const Status& st) {
  if (!st) throw std::runtime_error(st.error().message);
}

pack::ObjectParams object(const char* name, uint32_t label, uint32_t set, const FixtureOptions& o) {
  pack::ObjectParams p{};
  p.label = label;
  p.flags = pack::kObjectVisible | pack::kObjectHasCubes | (o.segmented ? 0u : uint32_t(pack::kObjectByValueRange));
  std::strncpy(p.name, name, sizeof p.name - 1);
  p.render_scale = 4;
  p.ambient = o.ambient;
  p.diffuse = o.diffuse;
  p.opacity = 1;
  p.silhouette_rgb[0] = p.silhouette_rgb[1] = p.silhouette_rgb[2] = 0;
  p.silhouette_strength = o.silhouette_strength;
  p.atlas_set = set;
  p.cube_size = 4;
  p.opacity_tf = set;
  return p;
}

// The OBJS payload: the fixture's objects, any extra ones, each record padded to the record size.
std::vector<std::byte> object_records(const std::vector<pack::ObjectParams>& objects, const FixtureOptions& o) {
  std::vector<pack::ObjectParams> all = objects;
  for (uint32_t i = uint32_t(all.size()); i < o.object_count; ++i) {
    pack::ObjectParams extra{};
    extra.label = 100 + i;
    std::snprintf(extra.name, sizeof extra.name, "extra %u", i);
    extra.render_scale = 1;
    all.push_back(extra);
  }
  std::vector<std::byte> out(all.size() * o.object_record_size, std::byte{0xA5});
  for (size_t i = 0; i < all.size(); ++i) std::memcpy(out.data() + i * o.object_record_size, &all[i], sizeof(all[i]));
  return out;
}

// Rewrites the header's minor version and its checksum (a pack "written by" that minor).
void set_minor_version(std::vector<std::byte>& bytes, uint16_t minor) {
  pack::FileHeader h;
  std::memcpy(&h, bytes.data(), sizeof h);
  if (h.version_minor == minor) return;
  h.version_minor = minor;
  h.header_checksum = xxhash64(&h, offsetof(pack::FileHeader, header_checksum));
  std::memcpy(bytes.data(), &h, sizeof h);
}

}  // namespace

Fixture make_fixture(const FixtureOptions& o) {
  Fixture f;
  const auto [X, Y, Z] = f.dims;
  f.volume.assign(size_t(X) * Y * Z, 10);
  f.labels.assign(f.volume.size(), 0);
  for (uint32_t z = 0; z < Z; ++z)
    for (uint32_t y = 0; y < Y; ++y)
      for (uint32_t x = 0; x < X; ++x) {
        const size_t i = (size_t(z) * Y + y) * X + x;
        auto d = [&](float cx) { return std::hypot(x + 0.5f - cx, y + 0.5f - 16.0f, z + 0.5f - 16.0f); };
        if (d(10) < 7) {
          f.volume[i] = 200;
          f.labels[i] = 1;
        } else if (d(22) < 7) {
          f.volume[i] = 120;
          f.labels[i] = 2;
        }
      }
  // Atlas 16 x 16 x 8 (S = 4, two sets of one layer). Set 0 red-dominant, set 1 green-dominant.
  f.atlas.assign(16 * 16 * 8 * 4, 0);
  for (uint32_t z = 0; z < 8; ++z)
    for (uint32_t y = 0; y < 16; ++y)
      for (uint32_t x = 0; x < 16; ++x) {
        uint8_t* t = &f.atlas[((size_t(z) * 16 + y) * 16 + x) * 4];
        const uint32_t set = z / 4;
        const uint8_t a = uint8_t(120 + x * 8), b = uint8_t(y * 6 + (z % 4) * 10);
        t[0] = set == 0 ? a : b;
        t[1] = set == 0 ? b : a;
        t[2] = uint8_t(20 + (z % 4) * 5);
        t[3] = 255;
      }
  // A valid tiling (SPEC.md TILE: neighbouring faces match): in scanline order each cell's -x, -y
  // and -z colours are its neighbours' +faces (pseudo-random at the boundary), its choice j random.
  f.tiling.resize(8 * 8 * 8);
  uint32_t state = 12345;
  const auto next = [&state] { return (state = state * 1664525u + 1013904223u) >> 16; };
  for (uint32_t z = 0; z < 8; ++z)
    for (uint32_t y = 0; y < 8; ++y)
      for (uint32_t x = 0; x < 8; ++x) {
        const auto cell = [&](uint32_t i, uint32_t j, uint32_t k) {
          return pack::cube_faces(f.tiling[(k * 8 + j) * 8 + i]);
        };
        const uint32_t a = x ? cell(x - 1, y, z).pos_x : next() % 2, b = y ? cell(x, y - 1, z).pos_y : next() % 2;
        const uint32_t c = z ? cell(x, y, z - 1).pos_z : next() % 2;
        f.tiling[(z * 8 + y) * 8 + x] = uint16_t(pack::cube_index(a, b, c, next() % 2));
      }
  f.objects = {object("red", o.segmented ? 5 : 0, 0, o), object("green", o.segmented ? 9 : 0, 1, o)};
  if (!o.segmented) {  // value ranges: red = 150..255, green = 100..149
    f.objects[0].value_min = 150;
    f.objects[0].value_max = 255;
    f.objects[1].value_min = 100;
    f.objects[1].value_max = 149;
  }

  PackWriter w;
  SectionShape vol;
  vol.element_type = pack::kElemU8;
  vol.rank = 3;
  vol.dims[0] = X, vol.dims[1] = Y, vol.dims[2] = Z;
  for (int a = 0; a < 3; ++a) vol.spacing[a] = o.spacing[size_t(a)];
  f.spacing = o.spacing;
  vol.value_range[0] = 10;
  vol.value_range[1] = 200;
  vol.params[pack::kVolumeValueOffset] = uint32_t(o.value_offset);
  const pack::VolumeGradients gradients = o.stored_gradients ? pack::kGradientsStored : pack::kGradientsDerived;
  vol.params[pack::kVolumeGradients] = gradients;
  std::vector<uint8_t> stored_voxels(f.volume.size());
  for (size_t i = 0; i < stored_voxels.size(); ++i) stored_voxels[i] = uint8_t(int32_t(f.volume[i]) - o.value_offset);
  must(w.add(pack::kKindVolume, 0, vol, bytes_of(stored_voxels)));
  if (o.segmented) {
    SectionShape m = vol;
    m.element_type = pack::kElemBytes;
    m.value_range[0] = m.value_range[1] = 0;
    must(w.add(pack::kKindMask, 0, m, bytes_of(mask_stream(f.labels, f.dims, f.objects, o.spacing)), pack::kCodecZstd));
  }
  const StoredVolume stored{f.dims,        o.spacing, pack::kElemU8, 10, 200, std::as_bytes(std::span(stored_voxels)),
                            o.value_offset};
  must(add_gpu_sections(w, stored, o.segmented ? std::span<const uint8_t>(f.labels) : std::span<const uint8_t>{},
                        pack::kCodecZstd, gradients));
  SectionShape tile;
  tile.element_type = pack::kElemU8;
  tile.rank = 3;
  tile.dims[0] = tile.dims[1] = tile.dims[2] = 8;
  tile.params[pack::kTilingColours] = 2;
  tile.params[pack::kTilingOrientation] = o.oblique_tiling ? pack::kTilingOblique : pack::kTilingAxisAligned;
  f.oblique_tiling = o.oblique_tiling;
  tile.params[pack::kTilingSpace] = o.metric_lookup ? pack::kTilingMetricSpace : pack::kTilingVoxelSpace;
  f.metric_lookup = o.metric_lookup;
  std::vector<uint8_t> t8(f.tiling.begin(), f.tiling.end());
  must(w.add(pack::kKindTiling, 0, tile, bytes_of(t8)));
  SectionShape atlas;
  atlas.element_type = pack::kElemU8;
  atlas.channels = 4;
  atlas.rank = 3;
  atlas.dims[0] = 16, atlas.dims[1] = 16, atlas.dims[2] = 8;
  atlas.params[pack::kAtlasSlotSize] = 4;
  atlas.params[pack::kAtlasSetCount] = 2;
  atlas.params[pack::kAtlasColours] = 2;
  atlas.params[pack::kAtlasLayersPerSet] = 1;
  must(w.add(pack::kKindAtlas, 0, atlas, bytes_of(f.atlas)));
  SectionShape objs;
  objs.element_type = pack::kElemStruct;
  objs.rank = 1;
  objs.dims[0] = std::max<uint32_t>(o.object_count, uint32_t(f.objects.size()));
  must(w.add(pack::kKindObjects, 0, objs, bytes_of(object_records(f.objects, o))));
  SectionShape tf;
  tf.element_type = pack::kElemF32;
  const uint32_t N = 64, G = o.rank3_tf > 0 ? uint32_t(o.rank3_tf) : 1, T = 2;
  tf.rank = o.rank3_tf > 0 ? 3 : 2;
  tf.dims[0] = N;
  if (o.rank3_tf > 0)
    tf.dims[1] = G, tf.dims[2] = T;
  else
    tf.dims[1] = T;
  tf.value_range[0] = 0;
  tf.value_range[1] = 1;
  std::vector<float> table(size_t(N) * G * T);
  for (uint32_t t = 0; t < T; ++t)
    for (uint32_t g = 0; g < G; ++g)
      for (uint32_t n = 0; n < N; ++n)
        table[(size_t(t) * G + g) * N + n] = float(n) / (N - 1) > 0.3f ? o.opacity : 0.0f;
  must(w.add(pack::kKindOpacity, 0, tf, bytes_of(table)));
  f.pack = w.finish_memory();
  set_minor_version(f.pack, o.version_minor);
  return f;
}

void write_file(const std::string& path, const std::vector<std::byte>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace limner::test

#include "engine_pack.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "limner/pack.h"
#include "limner/pack_gpu.h"
#include "limner/tiling.h"

namespace limner::bench {
namespace {

struct Nifti {
  uint32_t dims[3] = {0, 0, 0};
  float spacing[3] = {1, 1, 1};
  std::vector<uint8_t> voxels;
};

// NIfTI-1: 348-byte header (dim at 40, datatype at 70, pixdim at 76, vox_offset at 108).
Result<Nifti> read_nifti_u8(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return make_error(Errc::io_error, "cannot open " + path);
  std::vector<uint8_t> bytes;
  uint8_t buf[1 << 16];
  int n;
  while ((n = gzread(f, buf, sizeof buf)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  gzclose(f);
  if (bytes.size() < 352) return make_error(Errc::bad_input, path + ": shorter than a NIfTI-1 header");
  int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, bytes.data(), 4);
  if (sizeof_hdr != 348) return make_error(Errc::bad_input, path + ": not a little-endian NIfTI-1 file");
  int16_t dim[8], datatype;
  float pixdim[8], vox_offset;
  std::memcpy(dim, bytes.data() + 40, sizeof dim);
  std::memcpy(&datatype, bytes.data() + 70, 2);
  std::memcpy(pixdim, bytes.data() + 76, sizeof pixdim);
  std::memcpy(&vox_offset, bytes.data() + 108, 4);
  if (datatype != 2 || dim[0] < 3 || dim[1] <= 0 || dim[2] <= 0 || dim[3] <= 0)
    return make_error(Errc::bad_input, path + ": needs a 3D uint8 volume");
  Nifti v;
  for (int i = 0; i < 3; ++i) {
    v.dims[i] = uint32_t(dim[i + 1]);
    v.spacing[i] = pixdim[i + 1] > 0 ? pixdim[i + 1] : 1.0f;
  }
  const size_t count = size_t(v.dims[0]) * v.dims[1] * v.dims[2];
  const size_t offset = size_t(std::max(vox_offset, 352.0f));
  if (bytes.size() < offset || bytes.size() - offset < count)
    return make_error(Errc::truncated, path + ": voxel data truncated");
  v.voxels.assign(bytes.begin() + std::ptrdiff_t(offset), bytes.begin() + std::ptrdiff_t(offset + count));
  return v;
}

uint32_t hash(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352d;
  x ^= x >> 15;
  x *= 0x846ca68b;
  x ^= x >> 16;
  return x;
}

template <class T>
std::span<const std::byte> bytes_of(const std::vector<T>& v) {
  return {reinterpret_cast<const std::byte*>(v.data()), v.size() * sizeof(T)};
}

}  // namespace

Result<std::vector<std::byte>> make_engine_pack(const EnginePackOptions& o) {
  auto vol = read_nifti_u8(o.volume_path);
  if (!vol) return vol.error();
  const auto& v = *vol;
  uint8_t lo = 255, hi = 0;
  for (uint8_t x : v.voxels) lo = std::min(lo, x), hi = std::max(hi, x);

  // Atlas: a cube pack's, or two procedural sets (S = 16, k = 2): warm metal and cool steel.
  uint32_t S = 16, M = 2, k = 2, L = 1;
  std::vector<uint8_t> atlas;
  if (!o.cube_pack.empty()) {
    auto cubes = PackReader::open(o.cube_pack);
    if (!cubes) return cubes.error();
    const auto* a = cubes->find(pack::kKindAtlas);
    if (!a) return make_error(Errc::not_found, o.cube_pack + ": no ATLS section");
    auto data = cubes->read(*a, true);
    if (!data) return data.error();
    S = a->params[pack::kAtlasSlotSize], M = a->params[pack::kAtlasSetCount], k = a->params[pack::kAtlasColours];
    L = a->params[pack::kAtlasLayersPerSet];
    const auto* bytes = static_cast<const uint8_t*>(data->data());
    atlas.assign(bytes, bytes + data->size());
  } else {
    atlas.resize(size_t(4 * S) * (4 * S) * (M * L * S) * 4);
    const float base[2][3] = {{0.85f, 0.55f, 0.35f}, {0.55f, 0.65f, 0.8f}};
    for (uint32_t z = 0; z < M * L * S; ++z)
      for (uint32_t y = 0; y < 4 * S; ++y)
        for (uint32_t x = 0; x < 4 * S; ++x) {
          const uint32_t set = z / (L * S);
          const float grain = 0.75f + 0.25f * float(hash((z * 4 * S + y) * 4 * S + x) & 255) / 255.0f;
          const float streak = 0.9f + 0.1f * std::sin(float(x + 2 * z) * 0.8f);
          uint8_t* t = &atlas[((size_t(z) * 4 * S + y) * 4 * S + x) * 4];
          for (int c = 0; c < 3; ++c) t[c] = uint8_t(std::clamp(base[set][c] * grain * streak * 255.0f, 0.0f, 255.0f));
          t[3] = 255;
        }
  }
  const float render_scale = 4;
  uint32_t td[3];
  for (int i = 0; i < 3; ++i) td[i] = uint32_t(std::ceil(float(v.dims[i]) / render_scale));
  // A valid Wang tiling (neighbouring faces match), as the baker makes it.
  auto tiles = make_tiling({td[0], td[1], td[2]}, k, 17);
  if (!tiles) return tiles.error();
  const std::vector<uint8_t> tiling(tiles->cells.begin(), tiles->cells.end());

  std::vector<pack::ObjectParams> objects(2);
  const char* names[2] = {"casing", "core"};
  const float ranges[2][2] = {{60, 159}, {160, 255}};  // air (below 60) is no object
  for (int i = 0; i < 2; ++i) {
    auto& p = objects[size_t(i)];
    p = {};
    p.flags = pack::kObjectVisible | pack::kObjectByValueRange | pack::kObjectHasCubes;
    std::strncpy(p.name, names[i], sizeof p.name - 1);
    p.value_min = ranges[i][0];
    p.value_max = ranges[i][1];
    p.render_scale = render_scale;
    p.ambient = 0.35f;
    p.diffuse = 0.65f;
    p.opacity = 1;
    p.silhouette_strength = 0.5f;
    p.atlas_set = uint32_t(i) % M;
    p.cube_size = S;
    p.opacity_tf = 0;
  }
  // One opacity table over the data range: 0 below ramp_lo, linear up to ramp_max at ramp_hi.
  const uint32_t N = 256;
  std::vector<float> tf(N);
  for (uint32_t n = 0; n < N; ++n) {
    const float value = float(lo) + float(n) / (N - 1) * float(hi - lo);
    tf[n] = std::clamp((value - o.ramp_lo) / (o.ramp_hi - o.ramp_lo), 0.0f, 1.0f) * o.ramp_max;
  }

  PackWriter w;
  SectionShape s;
  s.element_type = pack::kElemU8;
  s.rank = 3;
  for (int i = 0; i < 3; ++i) s.dims[i] = v.dims[i], s.spacing[i] = v.spacing[i];
  s.value_range[0] = lo;
  s.value_range[1] = hi;
  if (auto st = w.add(pack::kKindVolume, 0, s, bytes_of(v.voxels)); !st) return st.error();
  const StoredVolume stored{{s.dims[0], s.dims[1], s.dims[2]},
                            {s.spacing[0], s.spacing[1], s.spacing[2]},
                            pack::kElemU8,
                            float(lo),
                            float(hi),
                            bytes_of(v.voxels)};
  if (auto st = add_gpu_sections(w, stored, {}, pack::kCodecZstd, pack::kGradientsStored); !st) return st.error();
  SectionShape t;
  t.element_type = pack::kElemU8;
  t.rank = 3;
  for (int i = 0; i < 3; ++i) t.dims[i] = td[i];
  t.params[pack::kTilingColours] = k;
  if (auto st = w.add(pack::kKindTiling, 0, t, bytes_of(tiling)); !st) return st.error();
  SectionShape a;
  a.element_type = pack::kElemU8;
  a.channels = 4;
  a.rank = 3;
  a.dims[0] = 4 * S, a.dims[1] = 4 * S, a.dims[2] = M * L * S;
  a.params[pack::kAtlasSlotSize] = S, a.params[pack::kAtlasSetCount] = M, a.params[pack::kAtlasColours] = k;
  a.params[pack::kAtlasLayersPerSet] = L;
  if (auto st = w.add(pack::kKindAtlas, 0, a, bytes_of(atlas)); !st) return st.error();
  SectionShape ob;
  ob.element_type = pack::kElemStruct;
  ob.dims[0] = uint32_t(objects.size());
  if (auto st = w.add(pack::kKindObjects, 0, ob, bytes_of(objects)); !st) return st.error();
  SectionShape f;
  f.element_type = pack::kElemF32;
  f.rank = 2;
  f.dims[0] = N, f.dims[1] = 1;
  f.value_range[0] = 0, f.value_range[1] = 1;
  if (auto st = w.add(pack::kKindOpacity, 0, f, bytes_of(tf)); !st) return st.error();
  return w.finish_memory();
}

}  // namespace limner::bench

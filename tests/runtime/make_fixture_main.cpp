// Writes the runtime test fixture as a file, for the CLI tests and for trying the tool:
//   make_runtime_fixture OUT.limner [segmented|unsegmented|silhouette|truncated|corrupt|objs_stride_192|objects_256]
// objs_stride_192: a 1.1 pack whose OBJS records are 192 bytes (readers read the first 160);
// objects_256: one object more than a pack may hold (pack::kMaxObjects), to be refused;
// large: the segmented fixture plus a 192 MiB unknown section (a save that takes a while);
// wide: a 8300x2x2 volume, wider than the software rasterisers' 3D textures, to be refused.
#include <cstdio>
#include <string>

#include <array>
#include <cstring>
#include <span>

#include "fixture.h"
#include "limner/pack.h"
#include "limner/pack_gpu.h"

namespace {

// The fixture plus one unknown section of `bytes` incompressible bytes (kept by every reader,
// copied by every save): a pack large enough that a save takes a while.
std::vector<std::byte> with_padding(const std::vector<std::byte>& pack, size_t bytes) {
  auto reader = limner::PackReader::open_memory(pack);
  limner::PackWriter writer;
  for (const auto& e : reader->sections()) (void)writer.add_stored(e, *reader->stored_view(e));
  std::vector<std::byte> pad(bytes);
  uint64_t x = 0x9E3779B97F4A7C15ull;
  for (auto& b : pad) x ^= x << 13, x ^= x >> 7, x ^= x << 17, b = std::byte(x);
  limner::SectionShape shape;  // bytes, rank 1
  (void)writer.add(limner::pack::fourcc('P', 'A', 'D', '0'), 0, shape, pad, limner::pack::kCodecNone);
  return writer.finish_memory();
}

// One value-range object over a 8300x2x2 u8 volume with its gradients derived.
std::vector<std::byte> wide_pack() {
  using namespace limner;
  const std::array<uint32_t, 3> dims{8300, 2, 2};
  std::vector<uint8_t> voxels(static_cast<size_t>(dims[0]) * dims[1] * dims[2]);
  for (size_t i = 0; i < voxels.size(); ++i) voxels[i] = uint8_t(i % 200);
  PackWriter w;
  SectionShape vol;
  vol.element_type = pack::kElemU8, vol.rank = 3;
  for (int a = 0; a < 3; ++a) vol.dims[a] = dims[size_t(a)];
  vol.value_range[1] = 199;
  vol.params[pack::kVolumeGradients] = pack::kGradientsDerived;
  const auto bytes = std::as_bytes(std::span(voxels));
  (void)w.add(pack::kKindVolume, 0, vol, bytes);
  (void)add_gpu_sections(w, StoredVolume{dims, {1, 1, 1}, pack::kElemU8, 0, 199, bytes}, {}, pack::kCodecZstd,
                         pack::kGradientsDerived);
  pack::ObjectParams o{};
  o.flags = pack::kObjectVisible | pack::kObjectByValueRange;
  std::strncpy(o.name, "all", sizeof o.name - 1);
  o.value_max = 199, o.render_scale = 1, o.ambient = 0.3f, o.diffuse = 0.7f, o.opacity = 1;
  SectionShape objs;
  objs.element_type = pack::kElemStruct, objs.rank = 1, objs.dims[0] = 1;
  (void)w.add(pack::kKindObjects, 0, objs, std::as_bytes(std::span(&o, 1)));
  return w.finish_memory();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: make_runtime_fixture OUT "
                 "[segmented|unsegmented|silhouette|truncated|corrupt|objs_stride_192|objects_256|large|wide]\n");
    return 2;
  }
  const std::string variant = argc > 2 ? argv[2] : "segmented";
  limner::test::FixtureOptions o;
  if (variant == "unsegmented") o.segmented = false;
  if (variant == "silhouette") o.silhouette_strength = 1;
  if (variant == "objs_stride_192") o.object_record_size = 192, o.version_minor = 1;
  if (variant == "objects_256") o.object_count = 256;
  std::vector<std::byte> bytes = variant == "wide" ? wide_pack() : limner::test::make_fixture(o).pack;
  if (variant == "truncated") bytes.resize(bytes.size() / 2);
  if (variant == "large") bytes = with_padding(bytes, size_t(192) << 20);
  if (variant == "corrupt") bytes[bytes.size() / 2] ^= std::byte{0xFF};  // inside a section payload
  limner::test::write_file(argv[1], bytes);
  return 0;
}

// libFuzzer target for the section views (pack_views.h, pack_gpu.h): any bytes through open_memory, then
// every read_x() and the validation-only checks, in the order the runtime and validate use them.
// Whatever the input, a view must return an error value or a view whose accessors are safe to
// use: no crash, no UB, no leak. Each input is tried as is and resealed (tests/format/reseal.h).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "limner/pack.h"
#include "limner/pack_gpu.h"
#include "limner/pack_views.h"
#include "reseal.h"  // tests/format

namespace {

constexpr uint64_t kMaxDecodedBytes = 64ull << 20;  // see fuzz_pack_reader.cpp

// Touches every element a view hands out, so out-of-bounds accessors show under ASan.
uint64_t touch(const limner::TilingView& t) {
  uint64_t sum = 0;
  for (size_t i = 0; i < t.cell_count(); ++i) sum += t.cube(i);
  return sum;
}

void exercise(const std::byte* data, size_t size) {
  using namespace limner;
  auto reader = PackReader::open_memory({data, size});
  if (!reader) return;
  uint64_t decoded = 0;
  for (const auto& e : reader->sections()) decoded += e.raw_size;
  if (decoded > kMaxDecodedBytes) return;
  const ViewOptions opts{.verify_checksum = true};
  std::optional<VolumeView> volume;
  if (auto v = read_volume(*reader, opts)) {
    if (v->bytes().size() != v->voxel_count() * pack::element_size(v->element_type)) __builtin_trap();
    (void)check_volume_values(*v);
    volume = std::move(*v);
  }
  ObjectTable objects;
  if (auto o = read_objects(*reader, opts)) {
    for (uint32_t i = 0; i < o->count(); ++i) (void)(*o)[i];
    objects = std::move(*o);
  }
  std::optional<AtlasView> atlas;
  if (auto a = read_atlas(*reader, &objects, opts)) {
    if (a->texels().size() != size_t(a->dims[0]) * a->dims[1] * a->dims[2] * 4) __builtin_trap();
    (void)check_atlas_unused_texels(*a, objects);
    atlas = std::move(*a);
  }
  if (auto t = read_tiling(*reader, atlas ? &*atlas : nullptr, opts)) (void)touch(*t);
  if (auto tf = read_opacity(*reader, &objects, opts))
    if (tf->values().size() != size_t(tf->entries) * tf->gradient_bins * tf->tables) __builtin_trap();
  if (volume) {
    if (auto b = read_boundary(*reader, *volume, objects, opts)) {
      if (b->texels().size() != volume->voxel_count()) __builtin_trap();
      (void)check_boundary_mixed_flags(*b);
    }
    // The GPU-ready sections (pack_gpu.h), as the runtime reads them.
    if (auto l = read_labels(*reader, volume->dims, objects.count()))
      if (l->texels().size() != volume->voxel_count()) __builtin_trap();
    if (auto g = read_gradients(*reader, volume->dims))
      if (g->texels().size() != volume->voxel_count() * 4) __builtin_trap();
    if (auto b = read_bricks(*reader, volume->dims, objects.count())) {
      if (b->ranges.size() != b->count() || b->offsets.size() != b->count() + 1) __builtin_trap();
      for (size_t i = 0; i < b->count(); ++i)
        for (uint32_t k = b->offsets[i]; k < b->offsets[i + 1]; ++k)
          if (b->objects.at(k) == 0) __builtin_trap();
    }
  }
  (void)reader->validate();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  limner::test::fuzz_as_is_and_resealed(data, size, exercise);
  return 0;
}

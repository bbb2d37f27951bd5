#include "rebrick.h"

#include "limner/pack.h"
#include "limner/pack_gpu.h"

namespace limner::bench {

Result<std::vector<std::byte>> with_brick_size(std::span<const std::byte> pack_bytes, uint32_t brick) {
  auto reader = PackReader::open_memory(pack_bytes);
  if (!reader) return reader.error();
  const auto* svol = reader->find(pack::kKindVolume);
  if (!svol) return make_error(Errc::not_found, "no SVOL");
  auto volume = reader->read(*svol);
  if (!volume) return volume.error();
  const std::array<uint32_t, 3> dims{svol->dims[0], svol->dims[1], svol->dims[2]};
  const StoredVolume v{dims,
                       {svol->spacing[0], svol->spacing[1], svol->spacing[2]},
                       svol->element_type,
                       svol->value_range[0],
                       svol->value_range[1],
                       volume->bytes()};
  std::vector<uint8_t> labels;
  if (const auto* labl = reader->find(pack::kKindLabels)) {
    auto l = reader->read(*labl);
    if (!l) return l.error();
    labels.assign(l->as<uint8_t>().begin(), l->as<uint8_t>().end());
  }
  PackWriter writer;
  for (const auto& e : reader->sections()) {
    if (e.kind == pack::kKindBricks) continue;
    auto stored = reader->stored_view(e);
    if (!stored) return stored.error();
    if (auto st = writer.add_stored(e, *stored); !st) return st.error();
  }
  const BrickGrid grid = compute_bricks(normalised_values(v), labels, dims, brick);
  SectionShape s;
  s.element_type = pack::kElemBytes, s.rank = 3;
  for (int a = 0; a < 3; ++a) s.dims[a] = grid.dims[a];
  s.params[pack::kBrickSize] = brick;
  s.params[pack::kBrickObjectEntries] = uint32_t(grid.objects.size());
  if (auto st = writer.add(pack::kKindBricks, 0, s, encode_bricks(grid), pack::kCodecZstd); !st) return st.error();
  return writer.finish_memory();
}

}  // namespace limner::bench

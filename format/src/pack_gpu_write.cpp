// add_gpu_sections: LABL, GRAD and BRCK into a PackWriter (the writer half of limner/pack_gpu.h).
#include <algorithm>
#include <cmath>

#include "limner/pack_gpu.h"

namespace limner {
namespace {

SectionShape voxel_shape(const StoredVolume& v, uint8_t channels) {
  SectionShape s;
  s.element_type = pack::kElemU8, s.channels = channels, s.rank = 3;
  for (int a = 0; a < 3; ++a) s.dims[a] = v.dims[a], s.spacing[a] = v.spacing[a];
  return s;
}

}  // namespace

Status add_gpu_sections(PackWriter& writer, const StoredVolume& volume, std::span<const uint8_t> labels,
                        pack::Codec codec, pack::VolumeGradients gradients, uint32_t brick) {
  if (!labels.empty() && labels.size() != volume.voxel_count())
    return make_error(Errc::invalid_argument, "labels cover " + std::to_string(labels.size()) + " voxels, the volume " +
                                                  std::to_string(volume.voxel_count()));
  const std::vector<uint16_t> norm = normalised_values(volume);
  if (!labels.empty()) {
    SectionShape s = voxel_shape(volume, 1);
    s.value_range[1] = float(*std::max_element(labels.begin(), labels.end()));
    if (auto st = writer.add(pack::kKindLabels, 0, s, std::as_bytes(labels), codec); !st) return st;
  }
  if (gradients == pack::kGradientsStored) {
    const Gradients g = compute_gradients(norm, volume.dims, volume.spacing);
    SectionShape s = voxel_shape(volume, 4);
    s.params[pack::kGradientMaxMilli] = uint32_t(std::lround(g.max_magnitude * 1000.0f));
    // Uncompressed, whatever `codec` says: it is the largest section (4 bytes a voxel)
    // and compresses only 2:1, and decoding it was half of the brain's load time
    // (bench/first_frame); stored as is, the runtime uploads it straight from the mapping.
    if (auto st = writer.add(pack::kKindGradients, 0, s, std::as_bytes(std::span(g.texels)), pack::kCodecNone); !st)
      return st;
  }
  const BrickGrid grid = compute_bricks(norm, labels, volume.dims, brick);
  SectionShape s;
  s.element_type = pack::kElemBytes, s.rank = 3;
  for (int a = 0; a < 3; ++a) s.dims[a] = grid.dims[a];
  s.params[pack::kBrickSize] = brick;
  s.params[pack::kBrickObjectEntries] = uint32_t(grid.objects.size());
  const std::vector<std::byte> payload = encode_bricks(grid);
  return writer.add(pack::kKindBricks, 0, s, payload, codec);
}

}  // namespace limner

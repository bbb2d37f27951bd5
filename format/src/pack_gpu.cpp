// The GPU-ready sections of format 1.2 (see limner/pack_gpu.h and SPEC.md).
#include "limner/pack_gpu.h"

#include <cstring>
#include <string>

namespace limner {
namespace {

std::string name_of(uint32_t kind) { return fourcc_string(kind) + " section"; }

Error fault(uint32_t kind, const std::string& what) { return make_error(Errc::corrupt, name_of(kind) + ": " + what); }

std::string dims_text(const uint32_t* d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

}  // namespace

Result<const pack::SectionEntry*> voxel_section_entry(const PackReader& reader, uint32_t kind, uint8_t channels,
                                                      const std::array<uint32_t, 3>& dims) {
  const auto* e = reader.find(kind);
  if (!e) return make_error(Errc::not_found, "pack has no " + name_of(kind));
  if (e->element_type != pack::kElemU8 || e->channels != channels || e->rank != 3)
    return fault(kind, "needs element type u8, " + std::to_string(channels) + " channel(s), rank 3");
  if (e->dims[0] != dims[0] || e->dims[1] != dims[1] || e->dims[2] != dims[2])
    return fault(kind, "dims " + dims_text(e->dims) + " differ from the SVOL dims " + dims_text(dims.data()));
  const uint64_t row = uint64_t(dims[0]) * channels;  // < 2^35
  if (dims[1] != 0 && row > UINT64_MAX / dims[1]) return fault(kind, "dims overflow");
  const uint64_t plane = row * dims[1];
  if (dims[2] != 0 && plane > UINT64_MAX / dims[2]) return fault(kind, "dims overflow");
  const uint64_t bytes = plane * dims[2];
  if (e->raw_size != bytes)
    return fault(kind,
                 "raw_size " + std::to_string(e->raw_size) + " is not " + std::to_string(bytes) + " (dims x channels)");
  return e;
}

Status check_labels(std::span<const uint8_t> texels, uint32_t object_count, uint64_t first) {
  for (size_t n = 0; n < texels.size(); ++n)
    if (texels[n] > object_count)
      return fault(pack::kKindLabels, "byte " + std::to_string(first + n) + " names object " +
                                          std::to_string(texels[n]) + " of " + std::to_string(object_count));
  return {};
}

namespace {

// The entry's shape for a per-voxel u8 section with `channels`, then its decoded payload.
Result<SectionData> read_voxel_section(const PackReader& reader, uint32_t kind, uint8_t channels,
                                       const std::array<uint32_t, 3>& dims) {
  auto e = voxel_section_entry(reader, kind, channels, dims);
  if (!e) return std::move(e).error();
  auto data = reader.read(**e, /*verify_checksum=*/true);
  if (!data) return std::move(data).error();
  if (data->size() != (*e)->raw_size)
    return fault(kind,
                 "decoded " + std::to_string(data->size()) + " bytes, expected " + std::to_string((*e)->raw_size));
  return data;
}

}  // namespace

std::array<uint32_t, 3> brick_grid_dims(const std::array<uint32_t, 3>& volume_dims, uint32_t brick) {
  std::array<uint32_t, 3> d{};
  if (brick == 0) return d;
  for (int i = 0; i < 3; ++i) d[i] = volume_dims[i] / brick + (volume_dims[i] % brick != 0);
  return d;
}

Result<LabelsView> read_labels(const PackReader& reader, const std::array<uint32_t, 3>& volume_dims,
                               uint32_t object_count) {
  auto data = read_voxel_section(reader, pack::kKindLabels, 1, volume_dims);
  if (!data) return std::move(data).error();
  LabelsView view{volume_dims, std::move(*data)};
  if (Status s = check_labels(view.texels(), object_count, 0); !s) return std::move(s).error();
  return view;
}

Result<GradientsView> read_gradients(const PackReader& reader, const std::array<uint32_t, 3>& volume_dims) {
  auto data = read_voxel_section(reader, pack::kKindGradients, 4, volume_dims);
  if (!data) return std::move(data).error();
  return GradientsView{volume_dims, std::move(*data)};
}

Result<BrickGrid> read_bricks(const PackReader& reader, const std::array<uint32_t, 3>& volume_dims,
                              uint32_t object_count) {
  const auto* e = reader.find(pack::kKindBricks);
  if (!e) return make_error(Errc::not_found, "pack has no " + name_of(pack::kKindBricks));
  const uint32_t brick = e->params[pack::kBrickSize], entries = e->params[pack::kBrickObjectEntries];
  if (brick < pack::kMinBrickSize || brick > pack::kMaxBrickSize)
    return fault(pack::kKindBricks, "params[0]: brick size " + std::to_string(brick) + " outside " +
                                        std::to_string(pack::kMinBrickSize) + ".." +
                                        std::to_string(pack::kMaxBrickSize));
  const auto grid = brick_grid_dims(volume_dims, brick);
  if (e->element_type != pack::kElemBytes || e->rank != 3 || e->dims[0] != grid[0] || e->dims[1] != grid[1] ||
      e->dims[2] != grid[2])
    return fault(pack::kKindBricks, "needs element type bytes, rank 3 and dims " + dims_text(grid.data()) +
                                        " (SVOL dims / brick size " + std::to_string(brick) + "), has " +
                                        dims_text(e->dims));
  const uint64_t count = uint64_t(grid[0]) * grid[1] * grid[2];
  if (e->raw_size != pack::brick_payload_size(count, entries))
    return fault(pack::kKindBricks, "raw_size " + std::to_string(e->raw_size) + " is not " +
                                        std::to_string(pack::brick_payload_size(count, entries)) + " (" +
                                        std::to_string(count) + " bricks, " + std::to_string(entries) +
                                        " object entries)");
  auto data = reader.read(*e, /*verify_checksum=*/true);
  if (!data) return std::move(data).error();
  return decode_bricks(data->bytes(), grid, brick, entries, object_count);
}

std::vector<std::byte> encode_bricks(const BrickGrid& g) {
  std::vector<std::byte> out(pack::brick_payload_size(g.count(), g.objects.size()));
  std::byte* p = out.data();
  auto copy = [&p](const void* from, size_t bytes, size_t advance) {  // memcpy must not see an empty vector's null
    if (bytes != 0) std::memcpy(p, from, bytes);
    p += advance;
  };
  copy(g.ranges.data(), g.ranges.size() * sizeof(pack::BrickRange), g.count() * sizeof(pack::BrickRange));
  copy(g.offsets.data(), g.offsets.size() * sizeof(uint32_t), (g.count() + 1) * sizeof(uint32_t));
  copy(g.objects.data(), g.objects.size(), g.objects.size());
  return out;
}

Result<BrickGrid> decode_bricks(std::span<const std::byte> payload, const std::array<uint32_t, 3>& grid_dims,
                                uint32_t brick, uint32_t entries, uint32_t object_count) {
  BrickGrid g;
  g.brick = brick;
  g.dims = grid_dims;
  const uint64_t count = g.count();
  if (payload.size() != pack::brick_payload_size(count, entries))
    return fault(pack::kKindBricks, "payload of " + std::to_string(payload.size()) + " bytes, expected " +
                                        std::to_string(pack::brick_payload_size(count, entries)));
  const uint64_t offsets_at = count * sizeof(pack::BrickRange),
                 objects_at = offsets_at + (count + 1) * sizeof(uint32_t);
  g.ranges.resize(count);
  if (offsets_at != 0) std::memcpy(g.ranges.data(), payload.data(), offsets_at);
  g.offsets.resize(count + 1);
  std::memcpy(g.offsets.data(), payload.data() + offsets_at, (count + 1) * sizeof(uint32_t));
  g.objects.assign(reinterpret_cast<const uint8_t*>(payload.data() + objects_at),
                   reinterpret_cast<const uint8_t*>(payload.data() + objects_at) + entries);
  for (uint64_t i = 0; i < count; ++i)
    if (g.ranges[i].value_min > g.ranges[i].value_max)
      return fault(pack::kKindBricks,
                   "brick " + std::to_string(i) + " (byte " + std::to_string(4 * i) + "): min > max");
  if (g.offsets[0] != 0 || g.offsets[count] != entries)
    return fault(pack::kKindBricks, "offsets must start at 0 and end at params[1] = " + std::to_string(entries) +
                                        " (byte " + std::to_string(offsets_at) + ")");
  for (uint64_t i = 0; i < count; ++i) {
    const uint32_t a = g.offsets[i], b = g.offsets[i + 1];
    if (b < a || b > entries)
      return fault(pack::kKindBricks, "offset " + std::to_string(i + 1) + " (byte " +
                                          std::to_string(offsets_at + 4 * (i + 1)) + ") decreases or passes the end");
    for (uint32_t k = a; k < b; ++k)
      if (g.objects[k] == 0 || g.objects[k] > object_count || (k > a && g.objects[k] <= g.objects[k - 1]))
        return fault(pack::kKindBricks, "object entry " + std::to_string(k) + " (byte " +
                                            std::to_string(objects_at + k) + ") is " + std::to_string(g.objects[k]) +
                                            ": objects are 1.." + std::to_string(object_count) +
                                            ", strictly ascending per brick");
  }
  return g;
}

}  // namespace limner

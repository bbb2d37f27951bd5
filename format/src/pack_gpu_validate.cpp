// validate() for the GPU-ready sections (SPEC.md "LABL", "GRAD", "BRCK", section 8): shapes on
// open, and on validation a recomputation from SVOL and LABL.
#include <cstdlib>
#include <cstring>

#include "limner/pack_gpu.h"
#include "limner/pack_views.h"
#include "pack_internal.h"

namespace limner::detail {
namespace {

const pack::SectionEntry* first_of(std::span<const pack::SectionEntry> entries, uint32_t kind) {
  for (const auto& e : entries)
    if (e.kind == kind && e.id == 0) return &e;
  return nullptr;
}

bool same_dims(const pack::SectionEntry& a, const pack::SectionEntry& b) {
  return a.dims[0] == b.dims[0] && a.dims[1] == b.dims[1] && a.dims[2] == b.dims[2];
}

// Every LABL byte names a segmented OBJS record, and BNDY byte 0 (when present) is the same object.
Status check_labels_against(const PackReader& reader, std::span<const uint8_t> labels) {
  auto objects = read_objects(reader, ViewOptions{.verify_checksum = false});
  if (!objects) return std::move(objects).error();
  std::vector<bool> by_value(objects->count() + 1, false);
  for (uint32_t i = 0; i < objects->count(); ++i)
    by_value[i + 1] = ((*objects)[i].flags & pack::kObjectByValueRange) != 0;
  for (size_t i = 0; i < labels.size(); ++i)
    if (by_value[labels[i]])
      return make_error(Errc::corrupt, "LABL section: byte " + std::to_string(i) + " names object " +
                                           std::to_string(labels[i]) + ", a by-value-range record");
  const auto* b = reader.find(pack::kKindBoundary);
  if (!b) return {};
  auto field = reader.read(*b);
  if (!field) return std::move(field).error();
  if (field->size() != labels.size() * 2)
    return make_error(Errc::corrupt, "BNDY and LABL cover different voxel counts");
  const auto bytes = field->as<uint8_t>();
  for (size_t i = 0; i < labels.size(); ++i)
    if (bytes[2 * i] != labels[i])
      return make_error(Errc::corrupt, "BNDY section: byte " + std::to_string(2 * i) + " names object " +
                                           std::to_string(bytes[2 * i]) + ", LABL says " + std::to_string(labels[i]));
  return {};
}

}  // namespace

std::optional<std::string> check_gpu_shape(const pack::SectionEntry& e) {
  const std::string name = fourcc_string(e.kind);
  switch (e.kind) {
    case pack::kKindLabels:
    case pack::kKindGradients: {
      const uint8_t channels = e.kind == pack::kKindLabels ? 1 : 4;
      if (e.element_type != pack::kElemU8 || e.channels != channels || e.rank != 3)
        return name + " must be u8 with " + std::to_string(channels) + " channel(s), rank 3 (dims = volume dims)";
      return std::nullopt;
    }
    case pack::kKindBricks: {
      const uint32_t brick = e.params[pack::kBrickSize];
      if (e.element_type != pack::kElemBytes || e.channels != 1 || e.rank != 3)
        return std::string("BRCK must be bytes, 1 channel, rank 3 (dims = the brick grid)");
      if (brick < pack::kMinBrickSize || brick > pack::kMaxBrickSize)
        return "BRCK brick size (params[0]) must be " + std::to_string(pack::kMinBrickSize) + ".." +
               std::to_string(pack::kMaxBrickSize) + ", is " + std::to_string(brick);
      constexpr uint32_t kMaxDim = 1u << 20;  // bricks of >= 2 voxels over <= 2^21-voxel axes; keeps count < 2^60
      if (e.dims[0] > kMaxDim || e.dims[1] > kMaxDim || e.dims[2] > kMaxDim) return std::string("BRCK dims too large");
      const uint64_t count = uint64_t(e.dims[0]) * e.dims[1] * e.dims[2];
      if (e.raw_size != pack::brick_payload_size(count, e.params[pack::kBrickObjectEntries]))
        return "BRCK raw_size " + std::to_string(e.raw_size) + " is not 8 x bricks + 4 + entries (params[1])";
      return std::nullopt;
    }
    default: return std::nullopt;
  }
}

// Recomputes GRAD and BRCK from SVOL and LABL and compares; checks LABL against the object count
// and the dims of all three. `reader` has passed every other check of validate().
Status check_gpu_sections(const PackReader& reader) {
  const auto entries = reader.sections();
  const pack::SectionEntry* volume = first_of(entries, pack::kKindVolume);
  const pack::SectionEntry* mask = first_of(entries, pack::kKindMask);
  const pack::SectionEntry* labels = first_of(entries, pack::kKindLabels);
  const pack::SectionEntry* objs = first_of(entries, pack::kKindObjects);
  const bool any = labels || first_of(entries, pack::kKindGradients) || first_of(entries, pack::kKindBricks);
  if (!any) return {};
  auto corrupt = [](const std::string& why) { return make_error(Errc::corrupt, why); };
  if (!volume) return corrupt("LABL, GRAD or BRCK without an SVOL section");
  if (pack::volume_gradients_derived(volume->params) && first_of(entries, pack::kKindGradients))
    return corrupt("GRAD section present, but SVOL params[1] says the player derives the gradients");
  if (bool(labels) != bool(mask)) return corrupt("LABL must exist exactly when MASK does (SPEC.md section 8)");
  if (labels && !same_dims(*labels, *volume)) return corrupt("LABL dims differ from SVOL dims");
  const std::array<uint32_t, 3> dims{volume->dims[0], volume->dims[1], volume->dims[2]};
  const uint32_t object_count = objs ? objs->dims[0] : 0;

  auto svol = reader.read(*volume);
  if (!svol) return std::move(svol).error();
  StoredVolume v;
  v.dims = dims;
  for (int a = 0; a < 3; ++a) v.spacing[a] = volume->spacing[a];
  v.element_type = volume->element_type;
  v.value_min = volume->value_range[0], v.value_max = volume->value_range[1];
  v.bytes = svol->bytes();
  v.value_offset = pack::volume_value_offset(volume->params);
  const std::vector<uint16_t> norm = normalised_values(v);

  std::span<const uint8_t> label_texels;
  std::optional<LabelsView> label_view;
  if (labels) {
    auto l = read_labels(reader, dims, object_count);
    if (!l) return std::move(l).error();
    label_view = std::move(*l);
    label_texels = label_view->texels();
    if (Status st = check_labels_against(reader, label_texels); !st) return st;
  }
  if (first_of(entries, pack::kKindGradients)) {
    auto g = read_gradients(reader, dims);
    if (!g) return std::move(g).error();
    const Gradients want = compute_gradients(norm, dims, v.spacing);
    const auto have = g->texels();
    for (size_t i = 0; i < have.size(); ++i)
      if (std::abs(int(have[i]) - int(want.texels[i])) > 1)
        return corrupt("GRAD section: byte " + std::to_string(i) + " is " + std::to_string(have[i]) +
                       ", the gradient of SVOL gives " + std::to_string(want.texels[i]));
  }
  if (const auto* b = first_of(entries, pack::kKindBricks)) {
    auto grid = read_bricks(reader, dims, object_count);
    if (!grid) return std::move(grid).error();
    if (!labels && !grid->objects.empty()) return corrupt("BRCK section lists objects but the pack has no LABL");
    const BrickGrid want = compute_bricks(norm, label_texels, dims, b->params[pack::kBrickSize]);
    for (size_t i = 0; i < want.count(); ++i)
      if (std::memcmp(&want.ranges[i], &grid->ranges[i], sizeof(pack::BrickRange)) != 0 ||
          want.offsets[i + 1] != grid->offsets[i + 1])
        return corrupt("BRCK section: brick " + std::to_string(i) + " (byte " + std::to_string(4 * i) +
                       ") differs from the bricks of SVOL and LABL");
    if (want.objects != grid->objects) return corrupt("BRCK section: the objects per brick differ from LABL's");
  }
  return {};
}

}  // namespace limner::detail

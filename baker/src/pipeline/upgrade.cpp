// limner-bake upgrade: a 1.0 / 1.1 pack becomes a 1.2 pack without re-synthesis. Every section
// but MASK and SVOL is copied byte for byte (entry and stored bytes); MASK is rewritten in the
// per-object form, and LABL, GRAD and BRCK are added (SPEC.md section 5, "1.2"). SVOL is stored as
// the bake stores it now: an integer scan as its integers, compressed, with GRAD left for the
// player to derive. A 1.2 pack whose SVOL is older (f32 of integers, uncompressed) or that stores
// GRAD has its SVOL rewritten and GRAD dropped; every other section is copied.
#include <filesystem>
#include <map>

#include "limner/pack_gpu.h"
#include "limner/pack_views.h"
#include "limner/pipeline.h"
#include "limner/temp_file.h"
#include "pipeline_internal.h"

namespace limner {
namespace {

bool is_gpu_section(uint32_t kind) {
  return kind == pack::kKindLabels || kind == pack::kKindGradients || kind == pack::kKindBricks;
}

// The old Int32Grid "labels" mask as OBJS index + 1 per voxel (0 for labels no record names).
Result<std::vector<uint8_t>> old_labels(const PackReader& old, const pack::SectionEntry& mask,
                                        const std::array<uint32_t, 3>& dims,
                                        const std::vector<pack::ObjectParams>& objects) {
  auto bytes = old.read(mask);
  if (!bytes) return std::move(bytes).error();
  auto labels = decode_label_mask(bytes->bytes(), {dims[0], dims[1], dims[2]});
  if (!labels) return Error{labels.error().code, "MASK section: " + labels.error().message};
  std::map<int32_t, uint8_t> object_of_label;
  for (size_t i = 0; i < objects.size(); ++i)
    if (!(objects[i].flags & pack::kObjectByValueRange)) object_of_label[int32_t(objects[i].label)] = uint8_t(i + 1);
  std::vector<uint8_t> out(labels->size(), 0);
  for (size_t i = 0; i < out.size(); ++i)
    if (auto it = object_of_label.find((*labels)[i]); it != object_of_label.end()) out[i] = it->second;
  return out;
}

// The 1.2 MASK (one level set per object, named and labelled as in OBJS) of the labels.
Result<std::vector<std::byte>> object_mask_stream(const std::array<uint32_t, 3>& dims, std::span<const uint8_t> labels,
                                                  const std::vector<pack::ObjectParams>& objects,
                                                  const std::array<float, 3>& spacing) {
  const std::vector<uint16_t> object_of_voxel(labels.begin(), labels.end());
  return encode_object_masks({dims[0], dims[1], dims[2]}, object_of_voxel, mask_objects(objects), spacing);
}

// SVOL as the bake writes it now (volume_encoding.cpp), from the values the view reads.
struct VolumeSection {
  SectionShape shape;
  detail::EncodedVolume encoded;
};

Result<VolumeSection> reencoded_volume(const PackReader& old) {
  auto view = read_volume(old);
  if (!view) return std::move(view).error();
  std::vector<float> values(view->voxel_count());
  const double offset = view->value_offset;
  if (view->element_type == pack::kElemU8) {
    const auto v = view->values<uint8_t>();
    for (size_t i = 0; i < values.size(); ++i) values[i] = float(v[i] + offset);
  } else if (view->element_type == pack::kElemU16) {
    const auto v = view->values<uint16_t>();
    for (size_t i = 0; i < values.size(); ++i) values[i] = float(v[i] + offset);
  } else {
    const auto v = view->values<float>();
    std::copy(v.begin(), v.end(), values.begin());
  }
  VolumeSection s;
  s.encoded = detail::encode_volume(values);
  s.shape.element_type = s.encoded.element_type, s.shape.rank = 3;
  for (int a = 0; a < 3; ++a) s.shape.dims[a] = view->dims[size_t(a)], s.shape.spacing[a] = view->spacing[size_t(a)];
  // The old range: GRAD and BRCK were normalised over it.
  s.shape.value_range[0] = view->value_min, s.shape.value_range[1] = view->value_max;
  s.shape.params[pack::kVolumeValueOffset] = uint32_t(s.encoded.offset);
  s.shape.params[pack::kVolumeGradients] = pack::kGradientsDerived;  // the bake's choice: GRAD is not stored
  return s;
}

Result<std::vector<std::byte>> validated(std::vector<std::byte> out) {
  // Re-validate before anything reaches the disk: a bad upgrade must not replace a good pack.
  auto check = PackReader::open_memory(out);
  if (!check) return Error{check.error().code, "upgraded pack: " + check.error().message};
  if (auto st = check->validate(); !st) return Error{st.error().code, "upgraded pack: " + st.error().message};
  return out;
}

// A 1.2 pack: SVOL rewritten where its encoding is older, GRAD dropped, every other section copied.
Result<std::vector<std::byte>> upgrade_volume_only(const PackReader& old, pack::Codec codec) {
  const pack::SectionEntry* svol = old.find(pack::kKindVolume);
  if (!svol) return make_error(Errc::corrupt, "pack has no SVOL section");
  if (auto st = old.validate(); !st) return std::move(st).error();
  auto volume = reencoded_volume(old);
  if (!volume) return std::move(volume).error();
  if (volume->encoded.element_type == svol->element_type && svol->codec == codec &&
      volume->encoded.offset == pack::volume_value_offset(svol->params) && !old.find(pack::kKindGradients))
    return make_error(Errc::invalid_argument, "pack is already format " + std::to_string(old.version_major()) + "." +
                                                  std::to_string(old.version_minor()) +
                                                  " with GPU-ready sections, its scan stored as the bake "
                                                  "stores it and gradients derived; nothing to upgrade");
  PackWriter writer;
  for (const auto& e : old.sections()) {
    if (e.kind == pack::kKindGradients) continue;  // the player derives it now
    if (e.kind == pack::kKindVolume) {
      if (auto st = writer.add(e.kind, e.id, volume->shape, volume->encoded.bytes, codec); !st)
        return std::move(st).error();
      continue;
    }
    auto stored = old.stored_view(e);
    if (!stored) return std::move(stored).error();
    if (auto st = writer.add_stored(e, *stored); !st) return std::move(st).error();
  }
  return validated(writer.finish_memory());
}

}  // namespace

Result<std::vector<std::byte>> upgrade_pack_memory(const PackReader& old, pack::Codec codec) {
  if (old.find(pack::kKindGradients) || old.find(pack::kKindBricks)) return upgrade_volume_only(old, codec);
  if (auto st = old.validate(); !st) return std::move(st).error();
  const auto* svol = old.find(pack::kKindVolume);
  if (!svol) return make_error(Errc::corrupt, "pack has no SVOL section to derive GRAD and BRCK from");
  const std::array<uint32_t, 3> dims{svol->dims[0], svol->dims[1], svol->dims[2]};
  auto volume = reencoded_volume(old);
  if (!volume) return std::move(volume).error();
  std::vector<pack::ObjectParams> objects;  // the format's view: record stride, count, labels
  if (old.find(pack::kKindObjects)) {
    auto table = read_objects(old);
    if (!table) return std::move(table).error();
    objects = table->to_vector();
  }

  std::vector<uint8_t> labels;
  PackWriter writer;
  for (const auto& e : old.sections()) {
    if (is_gpu_section(e.kind)) continue;
    if (e.kind == pack::kKindMask && e.id == 0) {
      auto l = old_labels(old, e, dims, objects);
      if (!l) return std::move(l).error();
      labels = std::move(*l);
      auto mask = object_mask_stream(dims, labels, objects, {svol->spacing[0], svol->spacing[1], svol->spacing[2]});
      if (!mask) return std::move(mask).error();
      SectionShape s;
      s.element_type = pack::kElemBytes, s.rank = 3;
      for (int a = 0; a < 3; ++a) s.dims[a] = dims[a], s.spacing[a] = svol->spacing[a];
      if (auto st = writer.add(pack::kKindMask, 0, s, *mask, codec); !st) return std::move(st).error();
      continue;
    }
    if (e.kind == pack::kKindVolume) {
      if (auto st = writer.add(e.kind, e.id, volume->shape, volume->encoded.bytes, codec); !st)
        return std::move(st).error();
      continue;
    }
    auto stored = old.stored_view(e);
    if (!stored) return std::move(stored).error();
    if (auto st = writer.add_stored(e, *stored); !st) return std::move(st).error();
  }
  const StoredVolume v{dims,
                       {svol->spacing[0], svol->spacing[1], svol->spacing[2]},
                       volume->encoded.element_type,
                       volume->shape.value_range[0],
                       volume->shape.value_range[1],
                       volume->encoded.bytes,
                       volume->encoded.offset};
  if (auto st = add_gpu_sections(writer, v, labels, codec, pack::kGradientsDerived); !st) return std::move(st).error();
  return validated(writer.finish_memory());
}

Result<UpgradeReport> upgrade_pack(const std::string& in, const std::string& out, const UpgradeOptions& options) {
  std::error_code ec;
  if (!options.force && std::filesystem::exists(out, ec))
    return make_error(Errc::invalid_argument, out + ": exists; pass --force to replace it");
  auto old = PackReader::open(in);
  if (!old) return Error{old.error().code, in + ": " + old.error().message};
  auto bytes = upgrade_pack_memory(*old, pack::kCodecZstd);
  if (!bytes) return Error{bytes.error().code, in + ": " + bytes.error().message};
  const std::string_view text(reinterpret_cast<const char*>(bytes->data()), bytes->size());
  if (auto st = write_file_atomically(out, text); !st) return Error{st.error().code, out + ": " + st.error().message};
  auto reread = PackReader::open_memory(*bytes);
  if (!reread) return reread.error();
  UpgradeReport r;
  r.old_bytes = old->header().file_size;
  r.new_bytes = bytes->size();
  for (const auto& e : reread->sections()) {  // the sections whose stored bytes are new
    const pack::SectionEntry* before = old->find(e.kind, e.id);
    if (!before || before->checksum != e.checksum || before->codec != e.codec)
      r.written.push_back(fourcc_string(e.kind));
  }
  for (const auto& e : old->sections())
    if (!reread->find(e.kind, e.id)) r.dropped.push_back(fourcc_string(e.kind));
  return r;
}

}  // namespace limner

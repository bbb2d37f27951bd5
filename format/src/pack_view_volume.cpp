// SVOL and OBJS views (SPEC.md "SVOL", "OBJS").
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "pack_views_internal.h"

namespace limner {

using detail::view_error;

Result<VolumeView> read_volume(const PackReader& reader, ViewOptions options) {
  const pack::SectionEntry* e = reader.find(pack::kKindVolume);
  if (!e) return make_error(Errc::not_found, "pack has no SVOL section");
  const uint8_t t = e->element_type;
  if ((t != pack::kElemU8 && t != pack::kElemU16 && t != pack::kElemF32) || e->channels != 1 || e->rank != 3)
    return view_error(*e, "element type (entry byte 9) must be u8, u16 or f32 with 1 channel, rank 3");
  uint64_t voxels = 1;
  for (int i = 0; i < 3; ++i) {
    if (e->dims[i] == 0)
      return view_error(*e, "dims[" + std::to_string(i) + "] (entry byte " + std::to_string(48 + 4 * i) + ") is 0");
    voxels *= e->dims[i];
    if (voxels > pack::kMaxVolumeVoxels)
      return view_error(*e, "dims " + detail::coords(e->dims[0], e->dims[1], e->dims[2]) + " exceed " +
                                std::to_string(pack::kMaxVolumeVoxels) + " voxels (pack::kMaxVolumeVoxels)");
  }
  if (e->raw_size != voxels * pack::element_size(t))
    return view_error(*e, "raw_size " + std::to_string(e->raw_size) + " is not dims x element size");
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(e->spacing[i]) && e->spacing[i] > 0))
      return view_error(*e, "spacing[" + std::to_string(i) + "] (entry byte " + std::to_string(64 + 4 * i) +
                                ") must be finite and > 0");
  if (!(std::isfinite(e->value_range[0]) && std::isfinite(e->value_range[1]) && e->value_range[0] <= e->value_range[1]))
    return view_error(*e, "value_range (entry byte 80) must be finite with min <= max");
  VolumeView v;
  v.dims = {e->dims[0], e->dims[1], e->dims[2]};
  v.spacing = {e->spacing[0], e->spacing[1], e->spacing[2]};
  v.element_type = t;
  v.value_min = e->value_range[0];
  v.value_max = e->value_range[1];
  v.value_offset = pack::volume_value_offset(e->params);
  v.gradients_derived = pack::volume_gradients_derived(e->params);
  v.entry = *e;
  if (!options.decode) return v;
  auto data = detail::read_view_section(reader, pack::kKindVolume, options, e);
  if (!data) return std::move(data).error();
  v.data = std::move(*data);
  return v;
}

namespace {
template <class T>
Status check_values(const VolumeView& v, const pack::SectionEntry& e) {
  const auto values = v.values<T>();
  for (size_t i = 0; i < values.size(); ++i) {
    const double x = double(values[i]) + double(v.value_offset);
    if (!(x >= v.value_min && x <= v.value_max))
      return view_error(e, "voxel " + std::to_string(i) + " (payload byte " + std::to_string(i * sizeof(T)) + ") is " +
                               std::to_string(x) + ", outside value_range [" + std::to_string(v.value_min) + ", " +
                               std::to_string(v.value_max) + "]");
  }
  return {};
}
}  // namespace

Status check_volume_values(const VolumeView& volume) {
  const pack::SectionEntry& e = volume.entry;
  if (volume.element_type == pack::kElemU8) return check_values<uint8_t>(volume, e);
  if (volume.element_type == pack::kElemU16) return check_values<uint16_t>(volume, e);
  return check_values<float>(volume, e);
}

pack::ObjectParams ObjectTable::operator[](uint32_t index) const {
  pack::ObjectParams o;  // the first 160 bytes of the record; a newer minor's fields follow
  std::memcpy(&o, data_.bytes().data() + size_t(index) * record_size_, sizeof(o));
  return o;
}

std::vector<pack::ObjectParams> ObjectTable::to_vector() const {
  std::vector<pack::ObjectParams> out(count_);
  for (uint32_t i = 0; i < count_; ++i) out[i] = (*this)[i];
  return out;
}

bool ObjectTable::any_with_cubes() const {
  for (uint32_t i = 0; i < count_; ++i)
    if ((*this)[i].flags & pack::kObjectHasCubes) return true;
  return false;
}

namespace {

// The first field of `o` that is not finite, or nullptr.
const char* non_finite_field(const pack::ObjectParams& o) {
  const struct {
    const char* name;
    float value;
  } fields[] = {{"value_min", o.value_min},
                {"value_max", o.value_max},
                {"render_scale", o.render_scale},
                {"ambient", o.ambient},
                {"diffuse", o.diffuse},
                {"opacity", o.opacity},
                {"silhouette_rgb[0]", o.silhouette_rgb[0]},
                {"silhouette_rgb[1]", o.silhouette_rgb[1]},
                {"silhouette_rgb[2]", o.silhouette_rgb[2]},
                {"silhouette_strength", o.silhouette_strength}};
  for (const auto& f : fields)
    if (!std::isfinite(f.value)) return f.name;
  return nullptr;
}

}  // namespace

Result<ObjectTable> read_objects(const PackReader& reader, ViewOptions options) {
  const pack::SectionEntry* e = reader.find(pack::kKindObjects);
  if (!e) return make_error(Errc::not_found, "pack has no OBJS section");
  const uint32_t count = e->dims[0];
  if (e->element_type != pack::kElemStruct || e->rank != 1)
    return view_error(*e, "element type (entry byte 9) must be struct, rank 1");
  if (count == 0)
    return view_error(*e, "dims[0] (entry byte 48) is 0: a pack with OBJS holds 1.." +
                              std::to_string(pack::kMaxObjects) + " objects");
  if (count > pack::kMaxObjects)
    return view_error(*e,
                      "dims[0] (entry byte 48): " + std::to_string(count) + " objects, more than the " +
                          std::to_string(pack::kMaxObjects) +
                          " a pack may hold (pack::kMaxObjects: label textures hold an object index + 1 in 8 bits)");
  if (e->raw_size % count || e->raw_size / count < sizeof(pack::ObjectParams) || e->raw_size / count > UINT32_MAX)
    return view_error(*e, "raw_size " + std::to_string(e->raw_size) + " is not " + std::to_string(count) +
                              " records of at least " + std::to_string(sizeof(pack::ObjectParams)) + " bytes");
  auto data = detail::read_view_section(reader, pack::kKindObjects, options, e);
  if (!data) return std::move(data).error();
  ObjectTable table;
  table.data_ = std::move(*data);
  table.count_ = count;
  table.record_size_ = uint32_t(e->raw_size / count);
  table.entry_ = *e;
  std::unordered_map<uint32_t, uint32_t> owner;  // label -> first record
  for (uint32_t i = 0; i < count; ++i) {
    const pack::ObjectParams o = table[i];
    const std::string at =
        "object " + std::to_string(i) + " (payload byte " + std::to_string(uint64_t(i) * table.record_size_) + ")";
    if (std::memchr(o.name, 0, sizeof(o.name)) == nullptr)
      return view_error(*e, at + ": name (record byte 8) is not NUL-terminated");
    const std::string named = at + " \"" + o.name + "\"";
    if (const char* field = non_finite_field(o)) return view_error(*e, named + ": " + field + " is not finite");
    if ((o.flags & pack::kObjectHasCubes) && !(o.render_scale > 0 && o.cube_size > 0))
      return view_error(
          *e, named + ": has cubes but render_scale (record byte 64) or cube_size (record byte 100) is not positive");
    if (o.flags & pack::kObjectByValueRange) continue;
    if (o.label == 0) return view_error(*e, named + ": label (record byte 0) is 0, the background");
    if (auto [it, fresh] = owner.emplace(o.label, i); !fresh)
      return view_error(
          *e, named + ": label " + std::to_string(o.label) + " is also object " + std::to_string(it->second) + "'s");
  }
  return table;
}

}  // namespace limner

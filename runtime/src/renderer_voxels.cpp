// The renderer's per-voxel textures, streamed from the pack a slab at a time (voxel_slabs.h):
// each slab is checked by the format's payload rules, then uploaded, so that the process holds one
// slab of a section, never all of it decoded (llvmpipe's textures are process memory too).
#include <future>
#include <optional>

#include "renderer.h"
#include "renderer_flags.h"
#include "voxel_slabs.h"

namespace limner::rt {
namespace {

std::span<const uint8_t> bytes_as_u8(std::span<const std::byte> b) {
  return {reinterpret_cast<const uint8_t*>(b.data()), b.size()};
}
std::span<const pack::BoundaryTexel> bytes_as_texels(std::span<const std::byte> b) {
  return {reinterpret_cast<const pack::BoundaryTexel*>(b.data()), b.size() / sizeof(pack::BoundaryTexel)};
}

// Byte 0 of each BNDY texel must be LABL's object: a field that disagrees would draw other
// objects' outlines.
Status check_same_objects(std::span<const uint8_t> labels, std::span<const pack::BoundaryTexel> texels,
                          uint64_t first) {
  for (size_t n = 0; n < texels.size() && n < labels.size(); ++n)
    if (texels[n].object != labels[n])
      return make_error(Errc::corrupt, "BNDY section: voxel " + std::to_string(first + n) + " (byte " +
                                           std::to_string(2 * (first + n)) + "): object " +
                                           std::to_string(texels[n].object) + ", but LABL says object " +
                                           std::to_string(labels[n]));
  return {};
}

}  // namespace

Error Renderer::pack_error(const Error& e) const {
  const std::string where = scene_.reader && !scene_.reader->path().empty() ? scene_.reader->path() : "pack";
  return Error{e.code, where + ": " + e.message};
}

Result<GLuint> Renderer::stream_texture_3d(const pack::SectionEntry& entry, GLenum internal, GLenum format, GLenum type,
                                           uint32_t voxel_bytes, bool linear, uint64_t* counter, const SlabCheck& check,
                                           SlabCompanion companion) {
  auto slabs = SlabReader::open(*scene_.reader, entry, scene_.dims, voxel_bytes);
  if (!slabs) return pack_error(slabs.error());
  std::optional<SlabReader> beside;
  if (companion.entry) {
    auto b = SlabReader::open(*scene_.reader, *companion.entry, scene_.dims, companion.voxel_bytes);
    if (!b) return pack_error(b.error());
    beside.emplace(std::move(b).value());
  }
  // Slab n + 1 is decoded and checked on other threads (the companion's on one more) while this
  // one uploads slab n: the decoding is most of the time.
  struct Slab {
    Status status;
    std::span<const std::byte> bytes;
    uint32_t z0 = 0, layers = 0;
  };
  std::vector<std::byte> buffers[2], beside_buffer;
  const auto decode = [&](int b) {
    Slab s;
    try {
      s.z0 = slabs->next_layer();
      const uint64_t first = slabs->first_voxel();
      std::future<Result<std::span<const std::byte>>> other;
      if (beside)
        other = std::async(std::launch::async, [&] { return beside->next(slabs->layers_per_slab(), beside_buffer); });
      auto bytes = slabs->next(slabs->layers_per_slab(), buffers[b]);
      s.layers = slabs->next_layer() - s.z0;
      Result<std::span<const std::byte>> other_bytes = std::span<const std::byte>{};
      if (beside) other_bytes = other.get();
      if (!bytes)
        s.status = bytes.error();
      else if (!other_bytes)
        s.status = other_bytes.error();
      else
        s.bytes = *bytes;
      if (s.status && check) s.status = check(s.bytes, *other_bytes, first);
    } catch (const std::exception& e) {  // nothing may escape a thread
      s.status = make_error(Errc::out_of_memory, fourcc_string(entry.kind) + " section: " + e.what());
    }
    return s;
  };
  const GLuint t = make_texture_3d(internal, format, type, scene_.dims, nullptr, linear, entry.raw_size, counter);
  std::future<Slab> pending = std::async(std::launch::async, decode, 0);
  for (int b = 0;; b ^= 1) {
    Slab slab = pending.get();
    const bool more = slab.status && !slabs->done();
    if (more) pending = std::async(std::launch::async, decode, b ^ 1);
    if (!slab.status) {
      glDeleteTextures(1, &t);
      return pack_error(slab.status.error());
    }
    glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, GLint(slab.z0), GLsizei(scene_.dims[0]), GLsizei(scene_.dims[1]),
                    GLsizei(slab.layers), format, type, slab.bytes.data());
    if (!more) break;
  }
  slabs->release();
  if (beside) beside->release();
  return t;
}

// LABL, or BNDY in its place (its object channel is the labels). Where both exist, the one not
// uploaded is read beside the other, slab for slab, for their rule across sections.
Status Renderer::upload_objects_field() {
  Scene& s = scene_;
  const std::array<uint32_t, 3> one{1, 1, 1};
  const uint8_t zero4[4] = {0, 0, 0, 0};
  const auto count = uint32_t(s.objects.size());
  has_labels_ = s.labels_entry != nullptr;
  has_boundary_ = s.boundary.has_value() && !(flags_ & LIMNER_RENDERER_NEAREST_OBJECTS);
  const pack::SectionEntry* labels = s.labels_entry;
  if (s.boundary && !labels) {  // an unsegmented pack's BNDY is still checked against its LABL
    auto l = voxel_section_entry(*s.reader, pack::kKindLabels, 1, s.dims);
    if (!l) return pack_error(l.error());
    labels = *l;
  }
  const auto check_pair = [&](std::span<const std::byte> label_bytes, std::span<const std::byte> field_bytes,
                              uint64_t first) -> Status {
    const auto l = bytes_as_u8(label_bytes);
    if (Status st = check_labels(l, count, first); !st) return st;
    if (!s.boundary) return {};
    const auto field = bytes_as_texels(field_bytes);
    if (Status st = check_boundary_texels(*s.boundary, field, first); !st) return st;
    return check_same_objects(l, field, first);
  };
  if (has_boundary_) {
    auto t = stream_texture_3d(
        s.boundary->entry, GL_RG8UI, GL_RG_INTEGER, GL_UNSIGNED_BYTE, 2, false, &memory_.labels,
        [&](std::span<const std::byte> field, std::span<const std::byte> l, uint64_t first) {
          return check_pair(l, field, first);
        },
        SlabCompanion{labels, 1});
    if (!t) return std::move(t).error();
    tex_boundary_ = *t;
  } else {
    tex_boundary_ = make_texture_3d(GL_RG8UI, GL_RG_INTEGER, GL_UNSIGNED_BYTE, one, zero4, false, 0, nullptr);
  }
  if (has_labels_ && !has_boundary_) {
    auto t = stream_texture_3d(
        *s.labels_entry, GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, 1, false, &memory_.labels,
        [&](std::span<const std::byte> l, std::span<const std::byte> field, uint64_t first) {
          return check_pair(l, field, first);
        },
        s.boundary ? SlabCompanion{&s.boundary->entry, 2} : SlabCompanion{});
    if (!t) return std::move(t).error();
    tex_labels_ = *t;
  } else {
    tex_labels_ = make_texture_3d(GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, one, zero4, false, 1, &memory_.labels);
  }
  return {};
}

}  // namespace limner::rt

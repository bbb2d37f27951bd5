// Pieces of the writers: entries from shapes, zstd compression, the header.
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <new>
#include <thread>

#include "pack_internal.h"

namespace limner::detail {

pack::SectionEntry entry_from_shape(uint32_t kind, uint32_t id, const SectionShape& shape, pack::Codec codec) {
  pack::SectionEntry e{};
  e.kind = kind;
  e.id = id;
  e.codec = codec;
  e.element_type = shape.element_type;
  e.channels = shape.channels;
  e.rank = shape.rank;
  for (int i = 0; i < 4; ++i) e.dims[i] = shape.dims[i];
  for (int i = 0; i < 3; ++i) e.spacing[i] = shape.spacing[i];
  e.value_range[0] = shape.value_range[0];
  e.value_range[1] = shape.value_range[1];
  for (int i = 0; i < 6; ++i) e.params[i] = shape.params[i];
  return e;
}

Result<std::vector<std::byte>> zstd_compress(std::span<const std::byte> bytes, int level) {
  try {
    std::vector<std::byte> out(ZSTD_compressBound(bytes.size()));
    ZSTD_CCtx* cctx = ZSTD_createCCtx();
    if (!cctx) return make_error(Errc::out_of_memory, "zstd: cannot create a compression context");
    ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, level);
    ZSTD_CCtx_setParameter(cctx, ZSTD_c_contentSizeFlag, 1);
    // Large sections on every core: zstd's jobs do not depend on the worker count, so the bytes are
    // the same on any machine with any core count. Small ones stay single-threaded, as written
    // before. A libzstd without threads refuses the parameter and compresses on one.
    constexpr size_t kThreadedFrom = size_t(8) << 20;
    if (bytes.size() >= kThreadedFrom)
      ZSTD_CCtx_setParameter(cctx, ZSTD_c_nbWorkers, int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u)));
    const size_t n = ZSTD_compress2(cctx, out.data(), out.size(), bytes.data(), bytes.size());
    ZSTD_freeCCtx(cctx);
    if (ZSTD_isError(n)) return make_error(Errc::invalid_argument, std::string("zstd: ") + ZSTD_getErrorName(n));
    out.resize(n);
    out.shrink_to_fit();  // a writer holds every section until it writes: keep the frame, not its bound
    return out;
  } catch (const std::bad_alloc&) {
    return make_error(Errc::out_of_memory,
                      "zstd: out of memory compressing " + std::to_string(bytes.size()) + " bytes");
  }
}

pack::FileHeader make_header(uint64_t table_offset, uint32_t count, uint64_t file_size, uint64_t required_features,
                             uint64_t table_checksum) {
  pack::FileHeader h{};
  std::memcpy(h.identifier, pack::kIdentifier, sizeof(h.identifier));
  h.version_major = pack::kVersionMajor;
  h.version_minor = pack::kVersionMinor;
  h.header_size = sizeof(pack::FileHeader);
  h.entry_size = sizeof(pack::SectionEntry);
  h.table_offset = table_offset;
  h.section_count = count;
  h.file_size = file_size;
  h.required_features = required_features;
  h.table_checksum = table_checksum;
  h.header_checksum = header_checksum(std::as_bytes(std::span(&h, 1)));
  return h;
}

}  // namespace limner::detail

// PackReader: maps a pack and checks its header and table (never its payloads) at open.
#define ZSTD_STATIC_LINKING_ONLY  // ZSTD_decompressBound
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <new>

#include "pack_internal.h"

namespace limner {

namespace {

using pack::kMaxHeaderOrEntrySize;

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof(buf), "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

Error corrupt(std::string m) { return make_error(Errc::corrupt, std::move(m)); }

}  // namespace

struct PackReader::Impl {
  std::string path;
  void* map = nullptr;
  size_t map_size = 0;
  std::span<const std::byte> bytes;
  int fd = -1;  // during open(): header and table are read with pread, so opening never faults pages in
  pack::FileHeader header{};
  std::vector<pack::SectionEntry> entries;
  ReaderOptions options;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (map) munmap(map, map_size);
  }

  uint64_t entry_offset(size_t i) const { return header.table_offset + uint64_t(i) * header.entry_size; }
  size_t index_of(const pack::SectionEntry& e) const {
    for (size_t i = 0; i < entries.size(); ++i)
      if (&entries[i] == &e) return i;
    for (size_t i = 0; i < entries.size(); ++i)
      if (std::memcmp(&entries[i], &e, sizeof(e)) == 0) return i;
    return entries.size();
  }
  std::string name(const pack::SectionEntry& e) const {
    const size_t i = index_of(e);
    if (i == entries.size())
      return "section (" + fourcc_string(e.kind) + " id " + std::to_string(e.id) + ", not in this pack)";
    return detail::describe_section(e, i, entry_offset(i));
  }
  Status parse();
  // Bytes [off, off+len) of the file, which the caller has bounds-checked.
  Result<std::span<const std::byte>> fetch(uint64_t off, uint64_t len, std::vector<std::byte>& buf) const;
};

Result<std::span<const std::byte>> PackReader::Impl::fetch(uint64_t off, uint64_t len,
                                                           std::vector<std::byte>& buf) const {
  if (fd < 0) return bytes.subspan(size_t(off), size_t(len));
  try {
    buf.resize(size_t(len));
  } catch (const std::bad_alloc&) {
    return make_error(Errc::out_of_memory,
                      "cannot read " + std::to_string(len) + " bytes at byte " + std::to_string(off));
  }
  size_t done = 0;
  while (done < len) {
    const ssize_t got = ::pread(fd, buf.data() + done, size_t(len) - done, off_t(off + done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0)
      return make_error(Errc::io_error, "cannot read byte " + std::to_string(off + done) + ": " +
                                            (got < 0 ? std::strerror(errno) : "unexpected end of file"));
    done += size_t(got);
  }
  return std::span<const std::byte>(buf);
}

Status PackReader::Impl::parse() {
  const uint64_t n = bytes.size();
  std::vector<std::byte> head_buf, table_buf;
  auto head_or = fetch(0, std::min<uint64_t>(n, kMaxHeaderOrEntrySize), head_buf);
  if (!head_or) return std::move(head_or).error();
  const std::span<const std::byte> head = *head_or;
  const size_t id_len = std::min<uint64_t>(n, sizeof(pack::kIdentifier));
  if (id_len > 0 && std::memcmp(head.data(), pack::kIdentifier, id_len) != 0) {
    if (n >= 7 && std::memcmp(head.data() + 1, "LIMNER", 6) == 0)
      return make_error(Errc::not_a_pack,
                        "identifier bytes 0..11 are damaged (was the file transferred in text mode?)");
    return make_error(Errc::not_a_pack, "not a Limner pack: identifier bytes 0..11 do not match");
  }
  if (n < sizeof(pack::FileHeader))
    return make_error(Errc::truncated, "file is " + std::to_string(n) + " bytes, shorter than the 128-byte header");
  std::memcpy(&header, head.data(), sizeof(header));
  const pack::FileHeader& h = header;
  const std::string reader_version = std::to_string(pack::kVersionMajor) + "." + std::to_string(pack::kVersionMinor);
  const std::string pack_version = std::to_string(h.version_major) + "." + std::to_string(h.version_minor);
  if (h.version_major > pack::kVersionMajor)
    return make_error(Errc::unsupported_version,
                      "pack format " + pack_version + " is newer than this reader (" + reader_version + ")");
  if (h.version_major < 1)
    return make_error(Errc::unsupported_version,
                      "pack format " + pack_version + " is not supported by this reader (" + reader_version + ")");
  if (h.header_size < sizeof(pack::FileHeader) || h.header_size > kMaxHeaderOrEntrySize || h.header_size % 8)
    return corrupt("header_size " + std::to_string(h.header_size) +
                   " (header byte 16) is not a multiple of 8 in 128..4096");
  if (h.header_size > n)
    return make_error(Errc::truncated, "file is " + std::to_string(n) + " bytes, shorter than its " +
                                           std::to_string(h.header_size) + "-byte header");
  const uint64_t hsum = detail::header_checksum(head.first(h.header_size));
  if (hsum != h.header_checksum)
    return make_error(Errc::checksum_mismatch, "header checksum (byte 120) is " + hex(h.header_checksum) +
                                                   " but the header hashes to " + hex(hsum));
  if (n < h.file_size)
    return make_error(Errc::truncated, "file is " + std::to_string(n) + " bytes but its header (byte 24) says " +
                                           std::to_string(h.file_size));
  if (n > h.file_size)
    return corrupt("file is " + std::to_string(n) + " bytes, longer than the file_size " + std::to_string(h.file_size) +
                   " its header (byte 24) gives");
  if (const uint64_t unknown = h.required_features & ~pack::kKnownFeatures)
    return make_error(Errc::unsupported_feature, "pack requires feature bits " + hex(unknown) +
                                                     " (header byte 48) unknown to this reader (" + reader_version +
                                                     ")");
  if (h.entry_size < sizeof(pack::SectionEntry) || h.entry_size > kMaxHeaderOrEntrySize || h.entry_size % 8)
    return corrupt("entry_size " + std::to_string(h.entry_size) +
                   " (header byte 20) is not a multiple of 8 in 128..4096");
  if (h.table_offset % pack::kSectionAlignment)
    return corrupt("table_offset " + std::to_string(h.table_offset) + " (header byte 32) is not a multiple of 64");
  if (h.table_offset < h.header_size)
    return corrupt("table_offset " + std::to_string(h.table_offset) + " overlaps the header");
  const uint64_t table_bytes = uint64_t(h.section_count) * h.entry_size;
  if (h.table_offset > h.file_size || table_bytes > h.file_size - h.table_offset)
    return corrupt("section table at byte " + std::to_string(h.table_offset) + " (" + std::to_string(h.section_count) +
                   " entries of " + std::to_string(h.entry_size) + " bytes) runs past the end of the file at byte " +
                   std::to_string(h.file_size));
  auto table_or = fetch(h.table_offset, table_bytes, table_buf);
  if (!table_or) return std::move(table_or).error();
  const std::byte* table = table_or->data();
  const uint64_t tsum = xxhash64(table, table_bytes);
  if (tsum != h.table_checksum)
    return make_error(Errc::checksum_mismatch, "section table checksum (header byte 64) is " + hex(h.table_checksum) +
                                                   " but the table at byte " + std::to_string(h.table_offset) +
                                                   " hashes to " + hex(tsum));
  const uint64_t table_end = h.table_offset + table_bytes;
  try {
    entries.resize(h.section_count);
  } catch (const std::bad_alloc&) {
    return make_error(Errc::out_of_memory, "cannot hold a table of " + std::to_string(h.section_count) + " sections");
  }
  for (size_t i = 0; i < entries.size(); ++i) {
    pack::SectionEntry& e = entries[i];
    std::memcpy(&e, table + uint64_t(i) * h.entry_size, sizeof(e));  // a newer minor's extra entry bytes are skipped
    const std::string where = detail::describe_section(e, i, entry_offset(i));
    if (auto why = detail::check_entry_shape(e)) return corrupt(where + ": " + *why);
    if (e.codec == pack::kCodecZstd && !(h.required_features & pack::kFeatureZstd))
      return corrupt(where + ": uses zstd but the header does not require the zstd feature");
    if (e.kind == pack::kKindAtlas && e.params[pack::kAtlasGutter] > 0 &&
        !(h.required_features & pack::kFeatureAtlasGutter))
      return corrupt(where + ": has a gutter but the header does not require the atlas-gutter feature");
    if (e.kind == pack::kKindTiling && e.params[pack::kTilingOrientation] == pack::kTilingOblique &&
        !(h.required_features & pack::kFeatureObliqueTiling))
      return corrupt(where + ": is oblique but the header does not require the oblique-tiling feature");
    if (e.kind == pack::kKindVolume && e.params[pack::kVolumeValueOffset] != 0 &&
        !(h.required_features & pack::kFeatureVolumeOffset))
      return corrupt(where + ": has a value offset but the header does not require the volume-offset feature");
    if (e.kind == pack::kKindVolume && pack::volume_gradients_derived(e.params) &&
        !(h.required_features & pack::kFeatureDerivedGradients))
      return corrupt(where + ": derives its gradients but the header does not require the derived-gradients feature");
    if (e.kind == pack::kKindTiling && e.params[pack::kTilingSpace] == pack::kTilingMetricSpace &&
        !(h.required_features & pack::kFeatureMetricLookup))
      return corrupt(where + ": has a metric lookup but the header does not require the metric-lookup feature");
    if (e.offset % pack::kSectionAlignment) return corrupt(where + ": offset is not a multiple of 64");
    if (e.offset < h.header_size) return corrupt(where + ": overlaps the header");
    if (e.offset > h.file_size || e.stored_size > h.file_size - e.offset)
      return corrupt(where + ": " + std::to_string(e.stored_size) +
                     " stored bytes run past the end of the file at byte " + std::to_string(h.file_size));
    if (e.stored_size > 0 && e.offset < table_end && h.table_offset < e.offset + e.stored_size)
      return corrupt(where + ": overlaps the section table at byte " + std::to_string(h.table_offset));
    for (size_t j = 0; j < i; ++j)
      if (entries[j].kind == e.kind && entries[j].id == e.id)
        return corrupt(where + ": same kind and id as section " + std::to_string(j));
  }
  std::vector<size_t> order(entries.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return entries[a].offset < entries[b].offset; });
  const pack::SectionEntry* prev = nullptr;
  size_t prev_index = 0;
  for (size_t i : order) {
    const pack::SectionEntry& e = entries[i];
    if (e.stored_size == 0) continue;
    if (prev && prev->offset + prev->stored_size > e.offset)
      return corrupt(detail::describe_section(e, i, entry_offset(i)) + ": overlaps section " +
                     std::to_string(prev_index) + " (" + fourcc_string(prev->kind) + " id " + std::to_string(prev->id) +
                     ", bytes " + std::to_string(prev->offset) + ".." +
                     std::to_string(prev->offset + prev->stored_size) + ")");
    prev = &e;
    prev_index = i;
  }
  return {};
}

PackReader::PackReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PackReader::PackReader(PackReader&&) noexcept = default;
PackReader& PackReader::operator=(PackReader&&) noexcept = default;
PackReader::~PackReader() = default;

Result<PackReader> PackReader::open_memory(std::span<const std::byte> bytes, ReaderOptions options) {
  auto impl = std::make_unique<Impl>();
  impl->bytes = bytes;
  impl->options = options;
  if (Status s = impl->parse(); !s) return std::move(s).error();
  PackReader reader(std::move(impl));
  if (options.verify_checksums)
    for (const auto& e : reader.sections())
      if (Status s = reader.verify(e); !s) return std::move(s).error();
  return reader;
}

Result<PackReader> PackReader::open(const std::string& path, ReaderOptions options) {
  auto fail = [&](Error e) { return make_error(e.code, path + ": " + e.message); };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail(make_error(Errc::io_error, std::string("cannot open: ") + std::strerror(errno)));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const int err = errno;
    ::close(fd);
    return fail(make_error(Errc::io_error, S_ISDIR(st.st_mode)
                                               ? std::string("is a directory")
                                               : std::string("not a regular file: ") + std::strerror(err)));
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options = options;
  if (st.st_size > 0) {
    void* map = mmap(nullptr, size_t(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
    if (map == MAP_FAILED) {
      const int err = errno;
      ::close(fd);
      return fail(make_error(Errc::io_error, std::string("cannot map: ") + std::strerror(err)));
    }
    impl->map = map;
    impl->map_size = size_t(st.st_size);
    impl->bytes = {static_cast<const std::byte*>(map), size_t(st.st_size)};
  }
  impl->fd = fd;
  Status parsed = impl->parse();
  impl->fd = -1;
  ::close(fd);  // the mapping stays valid
  if (!parsed) return fail(std::move(parsed).error());
  PackReader reader(std::move(impl));
  if (options.verify_checksums)
    for (const auto& e : reader.sections())
      if (Status s = reader.verify(e); !s) return fail(std::move(s).error());
  return reader;
}

uint16_t PackReader::version_major() const { return impl_->header.version_major; }
uint16_t PackReader::version_minor() const { return impl_->header.version_minor; }
const pack::FileHeader& PackReader::header() const { return impl_->header; }
std::span<const pack::SectionEntry> PackReader::sections() const { return impl_->entries; }
const std::string& PackReader::path() const { return impl_->path; }

const pack::SectionEntry* PackReader::find(uint32_t kind, uint32_t id) const {
  for (const auto& e : impl_->entries)
    if (e.kind == kind && e.id == id) return &e;
  return nullptr;
}

std::vector<const pack::SectionEntry*> PackReader::find_all(uint32_t kind) const {
  std::vector<const pack::SectionEntry*> out;
  for (const auto& e : impl_->entries)
    if (e.kind == kind) out.push_back(&e);
  return out;
}

namespace {
// The stored bytes of `e`, bounds-checked again: the caller may pass an entry that is not ours.
Result<std::span<const std::byte>> stored_bytes(std::span<const std::byte> file, const pack::SectionEntry& e,
                                                const std::string& name) {
  if (e.offset > file.size() || e.stored_size > file.size() - e.offset)
    return make_error(Errc::corrupt, name + ": stored bytes run past the end of the file");
  return file.subspan(size_t(e.offset), size_t(e.stored_size));
}
}  // namespace

Result<std::span<const std::byte>> PackReader::raw_view(const pack::SectionEntry& section) const {
  if (section.codec != pack::kCodecNone)
    return make_error(Errc::invalid_argument, impl_->name(section) + ": is zstd-compressed; use read()");
  return stored_bytes(impl_->bytes, section, impl_->name(section));
}

Result<std::span<const std::byte>> PackReader::stored_view(const pack::SectionEntry& section) const {
  return stored_bytes(impl_->bytes, section, impl_->name(section));
}

Status PackReader::verify(const pack::SectionEntry& section) const {
  auto stored = stored_bytes(impl_->bytes, section, impl_->name(section));
  if (!stored) return std::move(stored).error();
  const uint64_t h = xxhash64(stored->data(), stored->size());
  if (h != section.checksum)
    return make_error(Errc::checksum_mismatch, impl_->name(section) + ": checksum is " + hex(section.checksum) +
                                                   " but the stored bytes hash to " + hex(h));
  return {};
}

// What read() and stream() check before decoding: the stored bytes in the file, their checksum
// (when asked), the codec, and a zstd frame that can produce exactly raw_size bytes.
Result<std::span<const std::byte>> PackReader::checked_payload(const pack::SectionEntry& section,
                                                               bool verify_checksum) const {
  const std::string name = impl_->name(section);
  auto stored = stored_bytes(impl_->bytes, section, name);
  if (!stored) return std::move(stored).error();
  if (verify_checksum)
    if (Status s = verify(section); !s) return std::move(s).error();
  if (section.codec == pack::kCodecNone && section.raw_size != section.stored_size)
    return make_error(Errc::corrupt, name + ": codec none but raw_size != stored_size");
  if (section.codec != pack::kCodecNone && section.codec != pack::kCodecZstd)
    return make_error(Errc::corrupt, name + ": unknown codec " + std::to_string(section.codec));
  if (section.codec == pack::kCodecZstd)
    if (Status s = detail::check_zstd_frame(*stored, section.raw_size, name); !s) return std::move(s).error();
  return stored;
}

Result<SectionData> PackReader::read(const pack::SectionEntry& section, bool verify_checksum) const {
  auto stored = checked_payload(section, verify_checksum);
  if (!stored) return std::move(stored).error();
  if (section.codec == pack::kCodecNone) return SectionData::view(*stored);
  const std::string name = impl_->name(section);
  if (section.raw_size > SIZE_MAX / 2)
    return make_error(Errc::out_of_memory, name + ": raw_size " + std::to_string(section.raw_size) + " is too large");
  SectionData out;
  std::byte* writable = nullptr;
  try {
    out = SectionData::allocate(size_t(section.raw_size), writable);
  } catch (const std::bad_alloc&) {
    return make_error(Errc::out_of_memory, name + ": cannot allocate " + std::to_string(section.raw_size) + " bytes");
  }
  const size_t got = ZSTD_decompress(writable, out.size(), stored->data(), stored->size());
  if (ZSTD_isError(got)) return make_error(Errc::corrupt, name + ": zstd: " + ZSTD_getErrorName(got));
  if (got != section.raw_size)
    return make_error(Errc::corrupt, name + ": decoded " + std::to_string(got) + " bytes, raw_size is " +
                                         std::to_string(section.raw_size));
  return out;
}

Result<SectionStream> PackReader::stream(const pack::SectionEntry& section, bool verify_checksum) const {
  auto stored = checked_payload(section, verify_checksum);
  if (!stored) return std::move(stored).error();
  return detail::make_section_stream(*stored, section.codec == pack::kCodecZstd, section.raw_size,
                                     impl_->name(section));
}

void PackReader::release_pages(const pack::SectionEntry& section) const {
  if (!impl_->map) return;  // open_memory: the caller's bytes
  auto stored = stored_bytes(impl_->bytes, section, impl_->name(section));
  if (!stored || stored->empty()) return;
  // Whole pages inside the stored bytes only: a neighbouring section may be in use.
  const auto page = uintptr_t(sysconf(_SC_PAGESIZE));
  const auto first = (uintptr_t(stored->data()) + page - 1) / page * page;
  const auto last = (uintptr_t(stored->data()) + stored->size()) / page * page;
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_DONTNEED);
}

Status PackReader::validate() const {
  for (const auto& e : impl_->entries)
    if (Status s = verify(e); !s) return std::move(s).error();
  return detail::validate_payloads(*this);
}

}  // namespace limner

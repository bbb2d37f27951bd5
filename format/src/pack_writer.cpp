// PackWriter (in memory) and PackStreamWriter (straight to a temporary file), both atomic on disk.
#include <xxhash.h>

#include <algorithm>
#include <cstring>
#include <new>

#include "pack_internal.h"

namespace limner {

namespace {

using detail::align_up;

// Checks a new section against the shape rules and the ones already added; fills raw/stored size.
Result<pack::SectionEntry> prepare_entry(uint32_t kind, uint32_t id, const SectionShape& shape, uint64_t raw_size,
                                         pack::Codec codec, std::span<const pack::SectionEntry> existing) {
  SectionShape s = shape;
  if (s.element_type == pack::kElemBytes && s.rank == 1 && s.dims[0] == 0 && raw_size <= UINT32_MAX)
    s.dims[0] = uint32_t(raw_size);  // informational for opaque bytes
  pack::SectionEntry e = detail::entry_from_shape(kind, id, s, pack::kCodecNone);
  e.raw_size = e.stored_size = raw_size;
  const std::string where = fourcc_string(kind) + " id " + std::to_string(id);
  if (codec != pack::kCodecNone && codec != pack::kCodecZstd)
    return make_error(Errc::invalid_argument, where + ": unknown codec " + std::to_string(codec));
  if (auto why = detail::check_entry_shape(e)) return make_error(Errc::invalid_argument, where + ": " + *why);
  for (const auto& other : existing)
    if (other.kind == kind && other.id == id) return make_error(Errc::invalid_argument, where + ": added twice");
  e.codec = codec;
  return e;
}

uint64_t features_of(std::span<const pack::SectionEntry> entries) {
  uint64_t f = 0;
  for (const auto& e : entries) {
    if (e.codec == pack::kCodecZstd) f |= pack::kFeatureZstd;
    if (e.kind == pack::kKindAtlas && e.params[pack::kAtlasGutter] > 0) f |= pack::kFeatureAtlasGutter;
    if (e.kind == pack::kKindMask) f |= pack::kFeatureObjectMasks;  // this writer writes 1.2 packs
    if (e.kind == pack::kKindTiling && e.params[pack::kTilingOrientation] == pack::kTilingOblique)
      f |= pack::kFeatureObliqueTiling;
    if (e.kind == pack::kKindVolume && e.params[pack::kVolumeValueOffset] != 0) f |= pack::kFeatureVolumeOffset;
    if (e.kind == pack::kKindVolume && pack::volume_gradients_derived(e.params)) f |= pack::kFeatureDerivedGradients;
    if (e.kind == pack::kKindTiling && e.params[pack::kTilingSpace] == pack::kTilingMetricSpace)
      f |= pack::kFeatureMetricLookup;
  }
  return f;
}

std::vector<std::byte> table_bytes(std::span<const pack::SectionEntry> entries) {
  std::vector<std::byte> t(entries.size() * sizeof(pack::SectionEntry));
  if (!t.empty()) std::memcpy(t.data(), entries.data(), t.size());
  return t;
}

Result<std::vector<std::byte>> encode(std::span<const std::byte> bytes, pack::Codec codec, int level) {
  if (codec == pack::kCodecZstd) return detail::zstd_compress(bytes, level);
  try {
    return std::vector<std::byte>(bytes.begin(), bytes.end());
  } catch (const std::bad_alloc&) {
    return make_error(Errc::out_of_memory, "cannot copy " + std::to_string(bytes.size()) + " bytes");
  }
}

}  // namespace

// ---------------------------------------------------------------- PackWriter

struct PackWriter::Impl {
  WriterOptions options;
  std::vector<pack::SectionEntry> entries;  // offsets assigned by layout()
  std::vector<std::vector<std::byte>> stored;

  // The table right after the header, then the sections in stream order (pack::kStreamOrder) on
  // 64-byte boundaries, so that a reader of a download finds the table in its first bytes and a
  // first picture's sections before MASK and META. The table keeps the order of add().
  struct Layout {
    uint64_t table_offset = 0;
    uint64_t file_size = 0;
  };
  Layout layout() {
    Layout l;
    l.table_offset = align_up(sizeof(pack::FileHeader), pack::kSectionAlignment);
    uint64_t at = l.table_offset + entries.size() * sizeof(pack::SectionEntry);
    std::vector<size_t> order(entries.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return pack::stream_rank(entries[a].kind) < pack::stream_rank(entries[b].kind);
    });
    for (const size_t i : order) {
      entries[i].offset = align_up(at, pack::kSectionAlignment);
      at = entries[i].offset + entries[i].stored_size;
    }
    l.file_size = at;
    return l;
  }
  pack::FileHeader header(const Layout& l, std::span<const std::byte> table) const {
    return detail::make_header(l.table_offset, uint32_t(entries.size()), l.file_size, features_of(entries),
                               xxhash64(table.data(), table.size()));
  }
};

PackWriter::PackWriter(WriterOptions options) : impl_(std::make_unique<Impl>()) { impl_->options = options; }
PackWriter::~PackWriter() = default;
PackWriter::PackWriter(PackWriter&&) noexcept = default;
PackWriter& PackWriter::operator=(PackWriter&&) noexcept = default;

Status PackWriter::add(uint32_t kind, uint32_t id, const SectionShape& shape, std::span<const std::byte> bytes,
                       pack::Codec codec) {
  auto entry = prepare_entry(kind, id, shape, bytes.size(), codec, impl_->entries);
  if (!entry) return std::move(entry).error();
  auto stored = encode(bytes, codec, impl_->options.zstd_level);
  if (!stored) return std::move(stored).error();
  entry->stored_size = stored->size();
  entry->checksum = xxhash64(stored->data(), stored->size());
  impl_->entries.push_back(*entry);
  impl_->stored.push_back(std::move(stored).value());
  return {};
}

Status PackWriter::add_stored(const pack::SectionEntry& entry, std::span<const std::byte> stored) {
  const std::string where = fourcc_string(entry.kind) + " id " + std::to_string(entry.id);
  pack::SectionEntry e = entry;
  e.offset = 0;
  if (e.stored_size != stored.size())
    return make_error(Errc::invalid_argument, where + ": stored_size " + std::to_string(e.stored_size) + " but " +
                                                  std::to_string(stored.size()) + " bytes given");
  if (auto why = detail::check_entry_shape(e)) return make_error(Errc::invalid_argument, where + ": " + *why);
  if (xxhash64(stored.data(), stored.size()) != e.checksum)
    return make_error(Errc::checksum_mismatch, where + ": the stored bytes do not match the entry's checksum");
  for (const auto& other : impl_->entries)
    if (other.kind == e.kind && other.id == e.id) return make_error(Errc::invalid_argument, where + ": added twice");
  impl_->entries.push_back(e);
  impl_->stored.emplace_back(stored.begin(), stored.end());
  return {};
}

Status PackWriter::add_json(uint32_t kind, uint32_t id, std::string_view json, pack::Codec codec) {
  SectionShape shape;  // bytes, rank 1
  return add(kind, id, shape, std::as_bytes(std::span(json.data(), json.size())), codec);
}

std::vector<std::byte> PackWriter::finish_memory() {
  const Impl::Layout l = impl_->layout();
  const std::vector<std::byte> table = table_bytes(impl_->entries);
  const pack::FileHeader h = impl_->header(l, table);
  std::vector<std::byte> out(h.file_size);
  std::memcpy(out.data(), &h, sizeof(h));
  if (!table.empty()) std::memcpy(out.data() + l.table_offset, table.data(), table.size());
  for (size_t i = 0; i < impl_->entries.size(); ++i)
    if (!impl_->stored[i].empty())
      std::memcpy(out.data() + impl_->entries[i].offset, impl_->stored[i].data(), impl_->stored[i].size());
  return out;
}

Status PackWriter::write_file(const std::string& path) {
  const Impl::Layout l = impl_->layout();
  const std::vector<std::byte> table = table_bytes(impl_->entries);
  const pack::FileHeader h = impl_->header(l, table);
  auto file = detail::TempFile::create(path);
  if (!file) return std::move(file).error();
  if (Status s = file->write_at(0, std::as_bytes(std::span(&h, 1))); !s) return s;
  if (Status s = file->write_at(l.table_offset, table); !s) return s;
  for (size_t i = 0; i < impl_->entries.size(); ++i)
    if (Status s = file->write_at(impl_->entries[i].offset, impl_->stored[i]); !s) return s;
  if (Status s = file->set_size(h.file_size); !s) return s;
  return file->commit();
}

// ---------------------------------------------------------------- PackStreamWriter

struct PackStreamWriter::Impl {
  Impl(detail::TempFile f, WriterOptions o) : file(std::move(f)), options(o) {}
  detail::TempFile file;
  WriterOptions options;
  std::vector<pack::SectionEntry> entries;
  uint64_t cursor = sizeof(pack::FileHeader);  // end of the last section written
  bool committed = false;
  // The section being written by begin/append/end.
  bool open = false;
  pack::SectionEntry pending{};
  uint64_t pending_written = 0;
  std::unique_ptr<XXH64_state_t, decltype(&XXH64_freeState)> hash{nullptr, &XXH64_freeState};

  Status usable(const char* what) const {
    if (committed) return make_error(Errc::invalid_argument, std::string(what) + ": pack already committed");
    if (open && std::strcmp(what, "append") != 0 && std::strcmp(what, "end") != 0)
      return make_error(Errc::invalid_argument, std::string(what) + ": a section begun with begin() is still open");
    return {};
  }
};

Result<PackStreamWriter> PackStreamWriter::create(const std::string& path, WriterOptions options) {
  auto file = detail::TempFile::create(path);
  if (!file) return std::move(file).error();
  return PackStreamWriter(std::make_unique<Impl>(std::move(file).value(), options));
}

PackStreamWriter::PackStreamWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PackStreamWriter::PackStreamWriter(PackStreamWriter&&) noexcept = default;
PackStreamWriter& PackStreamWriter::operator=(PackStreamWriter&&) noexcept = default;
PackStreamWriter::~PackStreamWriter() = default;  // an uncommitted TempFile removes itself

Status PackStreamWriter::add(uint32_t kind, uint32_t id, const SectionShape& shape, std::span<const std::byte> bytes,
                             pack::Codec codec) {
  if (Status s = impl_->usable("add"); !s) return s;
  auto entry = prepare_entry(kind, id, shape, bytes.size(), codec, impl_->entries);
  if (!entry) return std::move(entry).error();
  std::vector<std::byte> compressed;
  std::span<const std::byte> stored = bytes;
  if (codec == pack::kCodecZstd) {
    auto c = detail::zstd_compress(bytes, impl_->options.zstd_level);
    if (!c) return std::move(c).error();
    compressed = std::move(c).value();
    stored = compressed;
  }
  entry->offset = align_up(impl_->cursor, pack::kSectionAlignment);
  entry->stored_size = stored.size();
  entry->checksum = xxhash64(stored.data(), stored.size());
  if (Status s = impl_->file.write_at(entry->offset, stored); !s) return s;
  impl_->cursor = entry->offset + entry->stored_size;
  impl_->entries.push_back(*entry);
  return {};
}

Status PackStreamWriter::begin(uint32_t kind, uint32_t id, const SectionShape& shape, uint64_t raw_size) {
  if (Status s = impl_->usable("begin"); !s) return s;
  auto entry = prepare_entry(kind, id, shape, raw_size, pack::kCodecNone, impl_->entries);
  if (!entry) return std::move(entry).error();
  impl_->hash.reset(XXH64_createState());
  if (!impl_->hash) return make_error(Errc::out_of_memory, "cannot create a hash state");
  XXH64_reset(impl_->hash.get(), 0);
  impl_->pending = *entry;
  impl_->pending.offset = align_up(impl_->cursor, pack::kSectionAlignment);
  impl_->pending_written = 0;
  impl_->open = true;
  return {};
}

Status PackStreamWriter::append(std::span<const std::byte> bytes) {
  if (Status s = impl_->usable("append"); !s) return s;
  if (!impl_->open) return make_error(Errc::invalid_argument, "append: no section begun");
  auto& e = impl_->pending;
  if (bytes.size() > e.raw_size - impl_->pending_written)
    return make_error(Errc::invalid_argument, fourcc_string(e.kind) + " id " + std::to_string(e.id) +
                                                  ": appended more than the " + std::to_string(e.raw_size) +
                                                  " bytes begun");
  XXH64_update(impl_->hash.get(), bytes.data(), bytes.size());
  const bool hole =
      bytes.size() >= 65536 && std::all_of(bytes.begin(), bytes.end(), [](std::byte b) { return b == std::byte{0}; });
  if (!hole)
    if (Status s = impl_->file.write_at(e.offset + impl_->pending_written, bytes); !s) return s;
  impl_->pending_written += bytes.size();
  return {};
}

Status PackStreamWriter::end() {
  if (Status s = impl_->usable("end"); !s) return s;
  if (!impl_->open) return make_error(Errc::invalid_argument, "end: no section begun");
  auto& e = impl_->pending;
  if (impl_->pending_written != e.raw_size)
    return make_error(Errc::invalid_argument, fourcc_string(e.kind) + " id " + std::to_string(e.id) + ": got " +
                                                  std::to_string(impl_->pending_written) + " of " +
                                                  std::to_string(e.raw_size) + " bytes");
  e.checksum = XXH64_digest(impl_->hash.get());
  impl_->cursor = e.offset + e.stored_size;
  impl_->entries.push_back(e);
  impl_->open = false;
  return {};
}

Status PackStreamWriter::commit() {
  if (Status s = impl_->usable("commit"); !s) return s;
  const uint64_t table_offset = align_up(impl_->cursor, pack::kSectionAlignment);
  const std::vector<std::byte> table = table_bytes(impl_->entries);
  // Sections are written as they come, so the table goes last here (PackWriter puts it first).
  const uint64_t file_size = table_offset + table.size();
  const pack::FileHeader h = detail::make_header(table_offset, uint32_t(impl_->entries.size()), file_size,
                                                 features_of(impl_->entries), xxhash64(table.data(), table.size()));
  if (Status s = impl_->file.write_at(table_offset, table); !s) return s;
  if (Status s = impl_->file.write_at(0, std::as_bytes(std::span(&h, 1))); !s) return s;
  if (Status s = impl_->file.set_size(h.file_size); !s) return s;
  if (Status s = impl_->file.commit(); !s) return s;
  impl_->committed = true;
  return {};
}

}  // namespace limner

// Reading and writing Limner illustration packs. See format/SPEC.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "limner/pack_format.h"
#include "limner/result.h"

namespace limner {

// Typed shape of a section's decoded payload.
struct SectionShape {
  uint8_t element_type = pack::kElemBytes;
  uint8_t channels = 1;
  uint8_t rank = 1;
  uint32_t dims[4] = {0, 1, 1, 1};
  float spacing[3] = {1, 1, 1};
  float value_range[2] = {0, 0};
  uint32_t params[6] = {0, 0, 0, 0, 0, 0};
};

// Decoded bytes of a section: either a view into the mapped file (codec none) or an owned buffer.
// The bytes never change once decoded, so copies share the buffer.
class SectionData {
 public:
  SectionData() = default;
  static SectionData view(std::span<const std::byte> bytes);
  // `size` bytes, not initialised, 64-byte aligned, for a decoder to fill through `writable`.
  // Buffers of megabytes ask the OS for huge pages: decoding into fresh memory is otherwise
  // mostly page faults (docs/format.md). Throws std::bad_alloc.
  static SectionData allocate(size_t size, std::byte*& writable);
  std::span<const std::byte> bytes() const { return view_; }
  const void* data() const { return view_.data(); }
  size_t size() const { return view_.size(); }
  bool is_view() const { return !owned_ && !view_.empty(); }

  template <class T>
  std::span<const T> as() const {  // caller checked element_type; data is 64-byte aligned
    return {reinterpret_cast<const T*>(view_.data()), view_.size() / sizeof(T)};
  }

 private:
  std::shared_ptr<const std::byte> owned_;
  std::span<const std::byte> view_;
};

// A section decoded front to back in pieces (PackReader::stream), so that a large section can be
// checked and uploaded without holding all of it decoded. Its frame is checked as read() checks it.
class SectionStream {
 public:
  SectionStream(SectionStream&&) noexcept;
  SectionStream& operator=(SectionStream&&) noexcept;
  ~SectionStream();
  // The next out.size() bytes (at most remaining()); Errc::corrupt when the frame is damaged.
  Status read(std::span<std::byte> out);
  uint64_t remaining() const;

  struct Impl;  // format/src/pack_stream.cpp
  explicit SectionStream(std::unique_ptr<Impl> impl);

 private:
  std::unique_ptr<Impl> impl_;
};

struct ReaderOptions {
  bool verify_checksums = false;  // verify every section's checksum at open (header and table always are)
};

// A validated, read-only pack. Opening checks the header and table only: bounds, overlaps,
// alignment, counts, sizes, codecs, header/table checksums. It never parses payloads.
class PackReader {
 public:
  static Result<PackReader> open(const std::string& path, ReaderOptions options = {});
  // The caller keeps `bytes` alive and unchanged for the reader's lifetime.
  static Result<PackReader> open_memory(std::span<const std::byte> bytes, ReaderOptions options = {});

  PackReader(PackReader&&) noexcept;
  PackReader& operator=(PackReader&&) noexcept;
  ~PackReader();

  uint16_t version_major() const;
  uint16_t version_minor() const;
  const pack::FileHeader& header() const;
  std::span<const pack::SectionEntry> sections() const;  // known and unknown kinds, in table order
  const std::string& path() const;                       // empty for open_memory

  // First section of `kind` with `id`, or nullptr.
  const pack::SectionEntry* find(uint32_t kind, uint32_t id = 0) const;
  std::vector<const pack::SectionEntry*> find_all(uint32_t kind) const;

  // Zero-copy view of a codec-none section's bytes (Errc::invalid_argument for zstd).
  Result<std::span<const std::byte>> raw_view(const pack::SectionEntry& section) const;
  // The section's bytes as stored, any codec (for copying a section unchanged into a new pack).
  Result<std::span<const std::byte>> stored_view(const pack::SectionEntry& section) const;
  // Decoded payload: a view for codec none, a fresh buffer for zstd (checks raw_size).
  Result<SectionData> read(const pack::SectionEntry& section, bool verify_checksum = false) const;
  // The same, in pieces: the frame header's checks now, the decoded bytes as the caller reads.
  Result<SectionStream> stream(const pack::SectionEntry& section, bool verify_checksum = false) const;
  // Lets the OS drop the mapped pages of a section's stored bytes (after it is decoded and no
  // view of it is kept): advice, for the process's memory; a later read maps them in again.
  void release_pages(const pack::SectionEntry& section) const;
  Status verify(const pack::SectionEntry& section) const;  // xxHash64 of stored bytes
  // Full check: everything open() checks, every checksum, every section decodes to raw_size,
  // and the shape of known kinds is consistent with raw_size.
  Status validate() const;

 private:
  struct Impl;
  explicit PackReader(std::unique_ptr<Impl> impl);
  Result<std::span<const std::byte>> checked_payload(const pack::SectionEntry& section, bool verify_checksum) const;
  std::unique_ptr<Impl> impl_;
};

struct WriterOptions {
  int zstd_level = 9;
};

// Builds a pack: the table (in the order of add) right after the header, then the sections in
// stream order (pack::kStreamOrder). write_file is atomic (temp file, fsync, rename).
class PackWriter {
 public:
  explicit PackWriter(WriterOptions options = {});
  ~PackWriter();
  PackWriter(PackWriter&&) noexcept;
  PackWriter& operator=(PackWriter&&) noexcept;

  // Adds a section; compresses at once when codec is zstd. The bytes are copied.
  Status add(uint32_t kind, uint32_t id, const SectionShape& shape, std::span<const std::byte> bytes,
             pack::Codec codec = pack::kCodecNone);
  Status add_json(uint32_t kind, uint32_t id, std::string_view json, pack::Codec codec = pack::kCodecZstd);
  // Copies a section of another pack as it is stored: its entry (but the offset) and its bytes,
  // byte for byte, after checking the entry's shape and its checksum against the bytes.
  Status add_stored(const pack::SectionEntry& entry, std::span<const std::byte> stored);

  std::vector<std::byte> finish_memory();      // the complete pack
  Status write_file(const std::string& path);  // atomic

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Streaming writer: sections go straight to a temporary file beside `path`; commit() writes the
// table and header, fsyncs and renames. Destroying it uncommitted removes the temporary file.
class PackStreamWriter {
 public:
  static Result<PackStreamWriter> create(const std::string& path, WriterOptions options = {});
  PackStreamWriter(PackStreamWriter&&) noexcept;
  PackStreamWriter& operator=(PackStreamWriter&&) noexcept;
  ~PackStreamWriter();
  Status add(uint32_t kind, uint32_t id, const SectionShape& shape, std::span<const std::byte> bytes,
             pack::Codec codec = pack::kCodecNone);
  // A large raw (codec none) section written in pieces: begin, append..., end. The appended
  // sizes must add up to the size the shape implies (for kElemBytes/kElemStruct: `raw_size`).
  // All-zero pieces of 64 KiB or more become holes, so a mostly empty pack stays sparse on disk.
  Status begin(uint32_t kind, uint32_t id, const SectionShape& shape, uint64_t raw_size);
  Status append(std::span<const std::byte> bytes);
  Status end();
  Status commit();

 private:
  struct Impl;
  explicit PackStreamWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

std::string fourcc_string(uint32_t kind);  // "ATLS"; non-printable bytes as \xNN
uint64_t xxhash64(const void* data, size_t size, uint64_t seed = 0);

}  // namespace limner

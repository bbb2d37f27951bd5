// Atomic file output for every writer of the project (packs, reports, plots): a temporary file
// beside the target, renamed over it only once complete and synced, so a failure or a crash
// never leaves a half-written output under the target's name.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "limner/result.h"

// Declared in detail, where common/src/temp_file.cpp defines it; spelled limner::TempFile outside.
namespace limner::detail {

class TempFile {
 public:
  static Result<TempFile> create(const std::string& target);  // "<target>.tmp-XXXXXX", mode 0644
  TempFile(TempFile&& o) noexcept;
  TempFile& operator=(TempFile&& o) noexcept;
  ~TempFile();  // removes the temporary file unless committed

  Status write_at(uint64_t offset, std::span<const std::byte> bytes);
  Status set_size(uint64_t size);
  Status commit();  // fsync, close, rename, fsync the directory
  const std::string& temp_path() const { return temp_path_; }

 private:
  TempFile(std::string target, std::string temp, int fd)
      : target_(std::move(target)), temp_path_(std::move(temp)), fd_(fd) {}
  void discard();
  std::string target_;
  std::string temp_path_;
  int fd_ = -1;
};

}  // namespace limner::detail

namespace limner {

using detail::TempFile;

// A whole small output (a report, a plot) written into a TempFile, not yet committed: the caller
// commits it once everything it belongs with is written, or drops it to leave nothing behind.
inline Result<TempFile> stage_file(const std::string& path, std::string_view bytes) {
  auto file = TempFile::create(path);
  if (!file.ok()) return file.error();
  if (Status s = file->write_at(0, std::as_bytes(std::span(bytes.data(), bytes.size()))); !s.ok()) return s.error();
  return file;
}

// Writes `bytes` to `path` atomically.
inline Status write_file_atomically(const std::string& path, std::string_view bytes) {
  auto file = stage_file(path, bytes);
  if (!file.ok()) return file.error();
  return file->commit();
}

}  // namespace limner

// rewrite_pack: copy, replace, re-validate, then an atomic rename (limner/pack_rewrite.h).
#include "limner/pack_rewrite.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "limner/temp_file.h"

namespace limner {

Result<PackFingerprint> fingerprint_pack(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return make_error(Errc::io_error, path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  pack::FileHeader header{};
  const bool stat_ok = ::fstat(fd, &st) == 0;
  const ssize_t got = stat_ok ? ::pread(fd, &header, sizeof header, 0) : -1;
  ::close(fd);
  if (!stat_ok || got < 0) return make_error(Errc::io_error, path + ": cannot read: " + std::strerror(errno));
  PackFingerprint f;
  f.size = uint64_t(st.st_size);
  f.mtime_ns = int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  f.device = uint64_t(st.st_dev), f.inode = uint64_t(st.st_ino);
  f.header_checksum = got == ssize_t(sizeof header) ? header.header_checksum : 0;
  return f;
}

namespace {

const SectionChange* change_for(std::span<const SectionChange> changes, const pack::SectionEntry& e) {
  for (const auto& c : changes)
    if (c.kind == e.kind && c.id == e.id) return &c;
  return nullptr;
}

Status add_change(PackWriter& writer, const SectionChange& c) {
  if (c.remove) return {};
  return writer.add(c.kind, c.id, c.shape, c.bytes, c.codec);
}

}  // namespace

Status rewrite_pack(const PackReader& original, const PackFingerprint& opened, std::span<const SectionChange> changes,
                    WriterOptions options) {
  const std::string& path = original.path();
  if (path.empty()) return make_error(Errc::invalid_argument, "rewrite_pack: the pack was not opened from a file");
  if (original.version_major() != pack::kVersionMajor || original.version_minor() != pack::kVersionMinor)
    return make_error(Errc::unsupported_version, path + ": a " + std::to_string(original.version_major()) + "." +
                                                     std::to_string(original.version_minor()) +
                                                     " pack cannot be saved into; run `limner-bake upgrade` first");
  PackWriter writer(options);
  for (const auto& e : original.sections()) {
    if (const SectionChange* c = change_for(changes, e)) {
      if (Status s = add_change(writer, *c); !s) return s;
      continue;
    }
    auto stored = original.stored_view(e);
    if (!stored) return std::move(stored).error();
    if (Status s = writer.add_stored(e, *stored); !s) return s;
  }
  for (const auto& c : changes)
    if (!original.find(c.kind, c.id))
      if (Status s = add_change(writer, c); !s) return s;

  const std::vector<std::byte> bytes = writer.finish_memory();
  {
    auto check = PackReader::open_memory(bytes);
    if (!check) return make_error(check.error().code, path + ": the new pack does not open: " + check.error().message);
    if (Status s = check->validate(); !s)
      return make_error(s.error().code, path + ": the new pack fails validation: " + s.error().message);
  }
  auto file = TempFile::create(path);
  if (!file) return std::move(file).error();
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) ::chmod(file->temp_path().c_str(), st.st_mode & 07777);  // keep the pack's mode
  if (Status s = file->write_at(0, bytes); !s) return s;
  // Checked last, just before the rename, so that a change made while this save ran is seen too.
  auto now = fingerprint_pack(path);
  if (!now) return std::move(now).error();
  if (!(*now == opened))
    return make_error(Errc::io_error, path + ": the pack changed on disk since it was opened; not replacing it");
  return file->commit();
}

}  // namespace limner

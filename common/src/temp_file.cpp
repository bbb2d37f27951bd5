// Atomic file output: write a temporary file beside the target, fsync, rename, fsync the directory.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "limner/temp_file.h"

namespace limner::detail {

namespace {
Error io_error(const std::string& what, const std::string& path, int err) {
  return make_error(Errc::io_error, path + ": " + what + ": " + std::strerror(err));
}
std::string parent_dir(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}
}  // namespace

Result<TempFile> TempFile::create(const std::string& target) {
  if (target.empty()) return make_error(Errc::invalid_argument, "empty output path");
  std::string name = target + ".tmp-XXXXXX";
  const int fd = mkstemp(name.data());
  if (fd < 0) return io_error("cannot create a temporary file beside it", target, errno);
  fchmod(fd, 0644);  // mkstemp makes 0600; a pack is a shareable document
  return TempFile(target, name, fd);
}

TempFile::TempFile(TempFile&& o) noexcept
    : target_(std::move(o.target_)), temp_path_(std::move(o.temp_path_)), fd_(o.fd_) {
  o.fd_ = -1;
  o.temp_path_.clear();
}

TempFile& TempFile::operator=(TempFile&& o) noexcept {
  if (this != &o) {
    discard();
    target_ = std::move(o.target_);
    temp_path_ = std::move(o.temp_path_);
    fd_ = o.fd_;
    o.fd_ = -1;
    o.temp_path_.clear();
  }
  return *this;
}

TempFile::~TempFile() { discard(); }

void TempFile::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_path_.empty()) ::unlink(temp_path_.c_str());
  temp_path_.clear();
}

Status TempFile::write_at(uint64_t offset, std::span<const std::byte> bytes) {
  if (fd_ < 0) return make_error(Errc::invalid_argument, target_ + ": output already closed");
  const std::byte* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::pwrite(fd_, p, left, off_t(offset));
    if (n < 0) {
      if (errno == EINTR) continue;
      return io_error("cannot write", temp_path_, errno);
    }
    p += n;
    left -= size_t(n);
    offset += uint64_t(n);
  }
  return {};
}

Status TempFile::set_size(uint64_t size) {
  if (fd_ < 0) return make_error(Errc::invalid_argument, target_ + ": output already closed");
  if (::ftruncate(fd_, off_t(size)) != 0) return io_error("cannot set the size", temp_path_, errno);
  return {};
}

Status TempFile::commit() {
  if (fd_ < 0) return make_error(Errc::invalid_argument, target_ + ": output already closed");
  if (::fsync(fd_) != 0) {
    const int err = errno;
    discard();
    return io_error("cannot sync", target_, err);
  }
  if (::close(fd_) != 0) {
    fd_ = -1;
    const int err = errno;
    discard();
    return io_error("cannot close", target_, err);
  }
  fd_ = -1;
  if (::rename(temp_path_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    discard();
    return io_error("cannot rename the temporary file onto it", target_, err);
  }
  temp_path_.clear();
  // Make the rename itself durable.
  const int dir = ::open(parent_dir(target_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return {};
}

}  // namespace limner::detail

// Checks that a file holds every byte its header promises, before a library reads it: the
// libraries (nifticlib, teem, OpenVDB, OpenImageIO) fill missing voxels with zeros or stop
// quietly on a cut gzip stream, so truncated files would otherwise bake as if whole.
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

#include "io/io_internal.h"

namespace limner::io {

Error truncated_error(const std::string& path, uint64_t got, uint64_t expected, const std::string& what) {
  return file_error(path, "truncated: got " + std::to_string(got) + " of " + std::to_string(expected) + " bytes" +
                              (what.empty() ? "" : " (" + what + ")"));
}

Status check_file_holds(const std::string& path, uint64_t expected, const std::string& what) {
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return file_error(path, "cannot read its size");
  if (size < expected) return truncated_error(path, size, expected, what);
  return {};
}

Result<GzipExtent> gzip_extent(const std::string& path, uint64_t offset) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return file_error(path, "cannot open");
  if (std::fseek(f.get(), long(offset), SEEK_SET) != 0) return file_error(path, "cannot seek to its data");
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) return file_error(path, "cannot start zlib");  // gzip or zlib header
  std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&z, &inflateEnd);
  std::vector<unsigned char> in(1 << 16), out(1 << 16);
  GzipExtent e;
  int rc = Z_OK;
  for (;;) {
    if (z.avail_in == 0) {
      z.avail_in = uInt(std::fread(in.data(), 1, in.size(), f.get()));
      z.next_in = in.data();
      if (z.avail_in == 0) break;  // the file ended
    }
    z.next_out = out.data();
    z.avail_out = uInt(out.size());
    rc = inflate(&z, Z_NO_FLUSH);
    e.bytes += out.size() - z.avail_out;
    if (rc == Z_STREAM_END) {
      // Another gzip member may follow (gzread reads them as one stream); anything else is
      // trailing bytes that gzread ignores too.
      e.ended = true;
      if (z.avail_in < 2) {
        const size_t kept = z.avail_in;
        if (kept) in[0] = *z.next_in;
        z.avail_in = uInt(kept + std::fread(in.data() + kept, 1, in.size() - kept, f.get()));
        z.next_in = in.data();
      }
      if (z.avail_in < 2 || z.next_in[0] != 0x1f || z.next_in[1] != 0x8b) break;
      inflateReset(&z);
      e.ended = false;
      continue;
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR)
      return file_error(path, std::string("corrupt gzip stream: ") + (z.msg ? z.msg : "zlib error"));
  }
  return e;
}

Status check_gzip_holds(const std::string& path, uint64_t offset, uint64_t expected, const std::string& what) {
  auto e = gzip_extent(path, offset);
  if (!e.ok()) return e.error();
  if (e->bytes < expected)
    return truncated_error(path, e->bytes, expected, what + (what.empty() ? "" : ", ") + "decompressed");
  if (!e->ended)
    return file_error(path, "truncated gzip stream: all " + std::to_string(expected) +
                                " bytes decompressed, but the stream has no end (its trailer is missing)");
  return {};
}

}  // namespace limner::io

namespace limner::io {
namespace {

// Sequential little-endian reads within a file of known size; a read past the end names the
// byte it needed.
class BoundedReader {
 public:
  BoundedReader(const std::string& path, uint64_t size) : in_(path, std::ios::binary), size_(size) {}
  bool read(void* out, uint64_t n) {
    if (n > size_ - std::min(pos_, size_)) return need(pos_ + n);
    in_.read(static_cast<char*>(out), std::streamsize(n));
    pos_ += n;
    return bool(in_);
  }
  template <class T>
  bool value(T& v) {
    return read(&v, sizeof v);
  }
  bool skip_string() {  // u32 length + bytes, as OpenVDB writes names and metadata values
    uint32_t n = 0;
    if (!value(n)) return false;
    return seek(pos_ + n);
  }
  bool seek(uint64_t at) {
    if (at > size_) return need(at);
    in_.seekg(std::streamoff(at));
    pos_ = at;
    return bool(in_);
  }
  uint64_t needed() const { return needed_; }

 private:
  bool need(uint64_t end) {
    needed_ = end;
    return false;
  }
  std::ifstream in_;
  uint64_t size_, pos_ = 0, needed_ = 0;
};

}  // namespace

// The layout of io::File (OpenVDB 10, file format >= 222 with grid offsets): magic, versions, a
// grid-offsets flag, a 36-character UUID, file metadata, the grid count, then per grid its
// descriptor (name, type, instance parent, grid/block/end positions) with its data up to `end`.
Status check_vdb_holds(const std::string& path) {
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return file_error(path, "cannot read its size");
  BoundedReader r(path, size);
  auto cut = [&](const char* what) { return truncated_error(path, size, r.needed(), what); };
  int64_t magic = 0;
  uint32_t version = 0, major = 0, minor = 0;
  char offsets = 0;
  if (!r.value(magic) || !r.value(version) || !r.value(major) || !r.value(minor) || !r.value(offsets))
    return r.needed() ? cut("file header") : file_error(path, "cannot read the file header");
  if (magic != 0x56444220) return file_error(path, "not an OpenVDB file");
  if (version < 222 || !offsets) return {};  // older layouts: left to OpenVDB's own checks
  uint32_t metadata = 0;
  if (!r.seek(8 + 12 + 1 + 36) || !r.value(metadata)) return cut("file header");
  for (uint32_t i = 0; i < metadata; ++i)
    if (!r.skip_string() || !r.skip_string() || !r.skip_string()) return cut("file metadata");
  int32_t grids = 0;
  if (!r.value(grids)) return cut("grid count");
  for (int32_t g = 0; g < grids; ++g) {
    int64_t grid_pos = 0, block_pos = 0, end_pos = 0;
    if (!r.skip_string() || !r.skip_string() || !r.skip_string() || !r.value(grid_pos) || !r.value(block_pos) ||
        !r.value(end_pos))
      return cut("grid descriptor");
    if (end_pos < 0) return file_error(path, "grid " + std::to_string(g) + " ends before the file starts");
    if (uint64_t(end_pos) > size) return truncated_error(path, size, uint64_t(end_pos), "grid " + std::to_string(g));
    if (!r.seek(uint64_t(end_pos))) return cut("grid descriptor");
  }
  return {};
}

}  // namespace limner::io

namespace limner::io {
namespace {

uint32_t be32(const unsigned char* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
}

// PNG: chunks (length, type, data, CRC) from byte 8 up to IEND, each wholly inside the file.
Status check_png(const std::string& path, const std::vector<unsigned char>& b) {
  uint64_t at = 8;
  while (at + 8 <= b.size()) {
    const uint64_t end = at + 12 + be32(&b[at]);
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    if (end > b.size()) return truncated_error(path, b.size(), end, "PNG chunk " + type);
    if (type == "IEND") return {};
    at = end;
  }
  return file_error(path, "truncated: got " + std::to_string(b.size()) + " bytes, the PNG ends before its IEND chunk");
}

// JPEG: marker segments with their lengths, entropy-coded data after each SOS, up to EOI.
Status check_jpeg(const std::string& path, const std::vector<unsigned char>& b) {
  auto no_end = [&] {
    return file_error(
        path, "truncated: got " + std::to_string(b.size()) + " bytes, the JPEG ends before its end-of-image marker");
  };
  uint64_t at = 2;
  while (at + 2 <= b.size()) {
    if (b[at] != 0xFF) return {};  // not a layout this check knows: left to the decoder
    const unsigned char marker = b[at + 1];
    if (marker == 0xD9) return {};  // EOI
    if (marker == 0xFF) {
      ++at;
      continue;
    }  // fill byte
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {
      at += 2;
      continue;
    }  // no length
    if (at + 4 > b.size()) return no_end();
    const uint64_t end = at + 2 + (uint64_t(b[at + 2]) << 8 | b[at + 3]);
    if (end > b.size()) return truncated_error(path, b.size(), end, "JPEG segment");
    at = end;
    if (marker != 0xDA) continue;
    // After SOS: entropy-coded bytes, where 0xFF is followed by 0 (stuffing) or a restart marker.
    while (at + 1 < b.size() && !(b[at] == 0xFF && b[at + 1] != 0 && !(b[at + 1] >= 0xD0 && b[at + 1] <= 0xD7))) ++at;
  }
  return no_end();
}

}  // namespace

Status check_image_holds(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() >= 8 && std::equal(kPng, kPng + 8, b.begin())) return check_png(path, b);
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return check_jpeg(path, b);
  return {};  // other formats: OpenImageIO's own checks
}

}  // namespace limner::io

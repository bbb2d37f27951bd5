// SectionStream: a section's payload decoded in pieces (ZSTD_decompressStream), and the frame
// checks it shares with PackReader::read.
#define ZSTD_STATIC_LINKING_ONLY  // ZSTD_decompressBound
#include <zstd.h>

#include <cstring>

#include "pack_internal.h"

namespace limner {

namespace detail {

Status check_zstd_frame(std::span<const std::byte> stored, uint64_t raw_size, const std::string& name) {
  const unsigned long long content = ZSTD_getFrameContentSize(stored.data(), stored.size());
  if (content == ZSTD_CONTENTSIZE_ERROR) return make_error(Errc::corrupt, name + ": stored bytes are not a zstd frame");
  if (content == ZSTD_CONTENTSIZE_UNKNOWN)
    return make_error(Errc::corrupt, name + ": zstd frame does not record its content size");
  if (content != raw_size)
    return make_error(Errc::corrupt, name + ": zstd frame holds " + std::to_string(content) +
                                         " bytes but raw_size is " + std::to_string(raw_size));
  const size_t frame = ZSTD_findFrameCompressedSize(stored.data(), stored.size());
  if (ZSTD_isError(frame) || frame != stored.size())
    return make_error(Errc::corrupt, name + ": stored bytes are not exactly one zstd frame");
  // The block headers bound what the frame can produce: refuse before allocating an absurd size.
  const unsigned long long bound = ZSTD_decompressBound(stored.data(), stored.size());
  if (bound == ZSTD_CONTENTSIZE_ERROR || bound < raw_size)
    return make_error(Errc::corrupt, name + ": zstd blocks cannot produce raw_size " + std::to_string(raw_size));
  return {};
}

}  // namespace detail

struct SectionStream::Impl {
  std::span<const std::byte> stored;
  uint64_t raw_size = 0;
  uint64_t produced = 0;
  std::string name;
  std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> zstd{nullptr, &ZSTD_freeDStream};  // null: codec none
  ZSTD_inBuffer in{};
  bool frame_done = false;  // zstd has seen the frame's end
};

SectionStream::SectionStream(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SectionStream::SectionStream(SectionStream&&) noexcept = default;
SectionStream& SectionStream::operator=(SectionStream&&) noexcept = default;
SectionStream::~SectionStream() = default;

uint64_t SectionStream::remaining() const { return impl_->raw_size - impl_->produced; }

Status SectionStream::read(std::span<std::byte> out) {
  Impl& s = *impl_;
  if (out.size() > remaining())
    return make_error(Errc::invalid_argument, s.name + ": asked for " + std::to_string(out.size()) + " bytes, " +
                                                  std::to_string(remaining()) + " remain");
  if (!s.zstd) {
    if (!out.empty()) std::memcpy(out.data(), s.stored.data() + s.produced, out.size());
    s.produced += out.size();
    return {};
  }
  ZSTD_outBuffer o{out.data(), out.size(), 0};
  while (o.pos < o.size) {
    const size_t before = o.pos, consumed = s.in.pos;
    const size_t r = ZSTD_decompressStream(s.zstd.get(), &o, &s.in);
    if (ZSTD_isError(r)) return make_error(Errc::corrupt, s.name + ": zstd: " + ZSTD_getErrorName(r));
    s.frame_done = r == 0;
    if (s.frame_done && o.pos < o.size)
      return make_error(Errc::corrupt, s.name + ": decoded " + std::to_string(s.produced + o.pos) +
                                           " bytes, raw_size is " + std::to_string(s.raw_size));
    if (o.pos == before && s.in.pos == consumed)  // the frame ended (or stalls) before raw_size bytes
      return make_error(Errc::corrupt, s.name + ": decoded " + std::to_string(s.produced + o.pos) +
                                           " bytes, raw_size is " + std::to_string(s.raw_size));
  }
  s.produced += o.pos;
  if (remaining() == 0 && !s.frame_done) {  // the frame's end (and its checksum, if any) must follow
    std::byte extra{};                      // room for one byte too many: zstd makes no progress into an empty buffer
    ZSTD_outBuffer one{&extra, 1, 0};
    const size_t r = ZSTD_decompressStream(s.zstd.get(), &one, &s.in);
    if (ZSTD_isError(r)) return make_error(Errc::corrupt, s.name + ": zstd: " + ZSTD_getErrorName(r));
    s.frame_done = r == 0;
    if (!s.frame_done || one.pos != 0)
      return make_error(Errc::corrupt,
                        s.name + ": the zstd frame holds more than raw_size " + std::to_string(s.raw_size) + " bytes");
  }
  return {};
}

namespace detail {

Result<SectionStream> make_section_stream(std::span<const std::byte> stored, bool zstd, uint64_t raw_size,
                                          std::string name) {
  auto impl = std::make_unique<SectionStream::Impl>();
  impl->stored = stored;
  impl->raw_size = raw_size;
  impl->name = std::move(name);
  if (zstd) {
    impl->zstd.reset(ZSTD_createDStream());
    if (!impl->zstd) return make_error(Errc::out_of_memory, impl->name + ": cannot create a zstd stream");
    ZSTD_initDStream(impl->zstd.get());
    impl->in = ZSTD_inBuffer{stored.data(), stored.size(), 0};
  }
  return SectionStream(std::move(impl));
}

}  // namespace detail
}  // namespace limner

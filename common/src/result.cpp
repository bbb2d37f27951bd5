#include "limner/result.h"

namespace limner {

const char* errc_name(Errc e) noexcept {
  switch (e) {
    case Errc::ok: return "ok";
    case Errc::io_error: return "io_error";
    case Errc::not_a_pack: return "not_a_pack";
    case Errc::truncated: return "truncated";
    case Errc::corrupt: return "corrupt";
    case Errc::checksum_mismatch: return "checksum_mismatch";
    case Errc::unsupported_version: return "unsupported_version";
    case Errc::unsupported_feature: return "unsupported_feature";
    case Errc::out_of_memory: return "out_of_memory";
    case Errc::invalid_argument: return "invalid_argument";
    case Errc::not_found: return "not_found";
    case Errc::bad_input: return "bad_input";
    case Errc::gl_error: return "gl_error";
    case Errc::cancelled: return "cancelled";
  }
  return "unknown";
}

}  // namespace limner

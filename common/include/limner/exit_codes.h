// The exit codes of limner-play and limner-bake: one table, from the error code (README.md,
// "Exit codes"). Scripts can tell a damaged pack from a missing file from a too-new format.
#pragma once

#include "limner/result.h"

namespace limner {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;      // bad input (volume, image, recipe), not found, any other failure
inline constexpr int kExitUsage = 2;        // bad command line: unknown option, bad option value
inline constexpr int kExitUnreadable = 3;   // a file cannot be opened, read or written (io_error)
inline constexpr int kExitMalformed = 4;    // not a pack, truncated, corrupt, checksum mismatch
inline constexpr int kExitUnsupported = 5;  // newer format version or unknown required feature
inline constexpr int kExitOutOfMemory = 6;
inline constexpr int kExitGraphics = 7;     // no OpenGL/EGL context, or a shader failed (gl_error)
inline constexpr int kExitCancelled = 130;  // interrupted (Ctrl-C): 128 + SIGINT, as shells report it

constexpr int exit_code(Errc e) noexcept {
  switch (e) {
    case Errc::ok: return kExitOk;
    case Errc::invalid_argument: return kExitUsage;
    case Errc::io_error: return kExitUnreadable;
    case Errc::not_a_pack:
    case Errc::truncated:
    case Errc::corrupt:
    case Errc::checksum_mismatch: return kExitMalformed;
    case Errc::unsupported_version:
    case Errc::unsupported_feature: return kExitUnsupported;
    case Errc::out_of_memory: return kExitOutOfMemory;
    case Errc::gl_error: return kExitGraphics;
    case Errc::cancelled: return kExitCancelled;
    case Errc::not_found:
    case Errc::bad_input: return kExitFailure;
  }
  return kExitFailure;
}

}  // namespace limner

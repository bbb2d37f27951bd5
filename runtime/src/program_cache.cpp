// Program-binary cache (see program_cache.h). Files are written to a temporary name and renamed,
// so a reader never sees half a binary; a stale or foreign binary just fails to load.
#include "program_cache.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "limner/pack.h"  // xxhash64

namespace limner::rt {
namespace {

std::filesystem::path cache_dir() {
  const char* setting = std::getenv("LIMNER_PROGRAM_CACHE");
  if (setting && std::strcmp(setting, "off") == 0) return {};
  if (setting && *setting) return setting;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "limner" / "programs";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "limner" / "programs";
  return {};
}

std::filesystem::path entry_path(const std::string& vertex, const std::string& fragment) {
  const std::filesystem::path dir = cache_dir();
  if (dir.empty()) return {};
  std::string key;
  for (GLenum name : {GL_VENDOR, GL_RENDERER, GL_VERSION}) {
    const auto* text = reinterpret_cast<const char*>(glGetString(name));
    key += text ? text : "?";
    key += '\n';
  }
  key += vertex + '\n' + fragment;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(xxhash64(key.data(), key.size())));
  return dir / (std::string(hex) + ".bin");
}

}  // namespace

GLuint load_cached_program(const std::string& vertex, const std::string& fragment) {
  const auto path = entry_path(vertex, fragment);
  if (path.empty()) return 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  if (bytes.size() <= sizeof(GLenum)) return 0;
  GLenum format = 0;
  std::memcpy(&format, bytes.data(), sizeof format);
  const GLuint program = glCreateProgram();
  glProgramBinary(program, format, bytes.data() + sizeof format, GLsizei(bytes.size() - sizeof format));
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  while (glGetError() != GL_NO_ERROR) {  // an unknown format raises GL_INVALID_ENUM: not our error
  }
  if (ok) return program;
  glDeleteProgram(program);
  return 0;
}

void store_cached_program(GLuint program, const std::string& vertex, const std::string& fragment) {
  const auto path = entry_path(vertex, fragment);
  if (path.empty()) return;
  GLint length = 0;
  glGetProgramiv(program, GL_PROGRAM_BINARY_LENGTH, &length);
  if (length <= 0) return;
  std::vector<char> bytes(sizeof(GLenum) + size_t(length));
  GLenum format = 0;
  GLsizei written = 0;
  glGetProgramBinary(program, length, &written, &format, bytes.data() + sizeof format);
  while (glGetError() != GL_NO_ERROR) {
  }
  if (written <= 0) return;
  std::memcpy(bytes.data(), &format, sizeof format);
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  const auto temp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::binary);
    out.write(bytes.data(), std::streamsize(sizeof format + size_t(written)));
    if (!out) {
      std::filesystem::remove(temp, ec);
      return;
    }
  }
  std::filesystem::rename(temp, path, ec);
  if (ec) std::filesystem::remove(temp, ec);
}

}  // namespace limner::rt

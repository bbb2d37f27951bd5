// Thin C++ wrapper over the C API (limner.h): move-only RAII handles. Nothing throws; failures
// leave an empty handle and limner_last_error() says why.
#pragma once

#include <string>
#include <utility>

#include "limner/limner.h"

namespace limner {

template <class T, void (*Destroy)(T*)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(T* p) : p_(p) {}
  Handle(Handle&& o) noexcept : p_(std::exchange(o.p_, nullptr)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) reset(std::exchange(o.p_, nullptr));
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset(T* p = nullptr) {
    if (p_) Destroy(p_);
    p_ = p;
  }
  T* get() const { return p_; }
  explicit operator bool() const { return p_ != nullptr; }

 private:
  T* p_ = nullptr;
};

using PackHandle = Handle<limner_pack, limner_pack_close>;
using RendererHandle = Handle<limner_renderer, limner_renderer_destroy>;
using HeadlessHandle = Handle<limner_headless, limner_headless_destroy>;

inline PackHandle open_pack(const std::string& path, limner_status* status = nullptr) {
  limner_pack* p = nullptr;
  const limner_status st = limner_pack_open(path.c_str(), &p);
  if (status) *status = st;
  return PackHandle(p);
}

// On the caller's current GL context; options may be null.
inline RendererHandle make_renderer(const PackHandle& pack, const limner_renderer_options* options = nullptr,
                                    limner_status* status = nullptr) {
  limner_renderer* r = nullptr;
  const limner_status st = limner_renderer_create(pack.get(), options, &r);
  if (status) *status = st;
  return RendererHandle(r);
}

inline HeadlessHandle make_headless(int width, int height, limner_status* status = nullptr) {
  limner_headless* h = nullptr;
  const limner_status st = limner_headless_create(width, height, &h);
  if (status) *status = st;
  return HeadlessHandle(h);
}

inline std::string last_error() { return limner_last_error(); }

}  // namespace limner

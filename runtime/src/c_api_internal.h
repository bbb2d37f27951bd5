// What the C API's translation units share: the handles' contents and the per-thread last error.
#pragma once

#include <exception>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "limner/limner.h"
#include "limner/pack.h"
#include "limner/pack_rewrite.h"
#include "limner/pack_views.h"
#include "limner/result.h"
#include "limner/view_section.h"
#include "renderer.h"

struct limner_pack {
  limner::PackReader reader;
  std::vector<limner::pack::ObjectParams> objects;  // for queries; empty if unreadable
  // Named views: parsed at open. A VIEW section that breaks the schema leaves the pack usable and
  // the view calls failing with this error.
  limner::views::ViewSet views;
  std::optional<limner::Error> views_error;
  // Saving (views, look) rewrites the file this pack was opened from, only if it still has the
  // fingerprint it had at open. Not set for packs opened from memory.
  std::optional<limner::PackFingerprint> opened;
};

struct limner_renderer {
  std::unique_ptr<limner::rt::Renderer> impl;
  std::vector<limner_object_params> defaults;  // every object's parameters at creation (views override them)
};

namespace limner::capi {

// Records `message` as this thread's last error and returns `status`.
limner_status fail(limner_status status, const std::string& message);
inline limner_status fail(const Error& e) { return fail(limner_status(int(e.code)), e.message); }

// Runs an entry point's body so that no exception crosses into C: each becomes a status and a
// message naming `what`.
template <class F>
limner_status guarded(const char* what, F&& f) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return fail(LIMNER_ERROR_OUT_OF_MEMORY, std::string(what) + ": out of memory");
  } catch (const std::exception& e) {
    return fail(LIMNER_ERROR_INVALID_ARGUMENT, std::string(what) + ": " + e.what());
  } catch (...) {
    return fail(LIMNER_ERROR_INVALID_ARGUMENT, std::string(what) + ": unexpected failure");
  }
}

// limner_pack_open's work: the file's fingerprint, then the pack, its objects and its views.
limner_status open_pack_file(const char* path, limner_pack** out);

// Reads the views of `pack->reader` into `pack` (or records why they cannot be read).
void load_views(limner_pack& pack);

}  // namespace limner::capi

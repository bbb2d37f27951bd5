// The C API's named views and saves (limner.h "Named views"): over view_state.h, with every
// entry point catching everything, as in c_api.cpp.
#include <new>
#include <string>

#include "c_api_internal.h"
#include "view_state.h"

using limner::capi::fail;
using limner::capi::guarded;

namespace limner::capi {

void load_views(limner_pack& pack) {
  auto set = views::read_views(pack.reader);
  pack.views = set ? std::move(*set) : views::ViewSet{};
  pack.views_error = set ? std::nullopt : std::optional<Error>(set.error());
}

}  // namespace limner::capi

namespace {

std::string pack_name(const limner_pack& pack) {
  return pack.reader.path().empty() ? std::string("pack") : pack.reader.path();
}

// The pack's views, or the failure that the VIEW section is unreadable.
limner_status readable_views(const limner_pack& pack) {
  if (pack.views_error) return fail(*pack.views_error);
  return LIMNER_OK;
}

limner_status savable(const limner_pack& pack, const char* what) {
  if (!pack.opened) return fail(LIMNER_ERROR_INVALID_ARGUMENT, std::string(what) + ": the pack was opened from memory");
  return readable_views(pack);
}

// After a save the file is the new pack: read it again, as limner_pack_open does, so that the
// next save compares against it.
limner_status reopen(limner_pack& pack) {
  limner_pack* fresh = nullptr;
  if (limner_status st = limner::capi::open_pack_file(pack.reader.path().c_str(), &fresh); st != LIMNER_OK) return st;
  pack = std::move(*fresh);
  delete fresh;
  return LIMNER_OK;
}

limner_status save(limner_pack& pack, const limner::views::ViewSet& set) {
  if (limner::Status s = limner::rt::save_views(pack.reader, *pack.opened, set); !s) return fail(s.error());
  return reopen(pack);
}

}  // namespace

extern "C" {

limner_status limner_pack_view_count(const limner_pack* pack, uint32_t* out_count) {
  if (!pack || !out_count) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_pack_view_count: NULL argument");
  *out_count = 0;
  if (limner_status st = readable_views(*pack); st != LIMNER_OK) return st;
  *out_count = uint32_t(pack->views.views.size());
  return LIMNER_OK;
}

limner_status limner_pack_view_name(const limner_pack* pack, uint32_t index, const char** out_name) {
  if (!pack || !out_name) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_pack_view_name: NULL argument");
  *out_name = nullptr;
  if (limner_status st = readable_views(*pack); st != LIMNER_OK) return st;
  if (index >= pack->views.views.size())
    return fail(LIMNER_ERROR_NOT_FOUND, pack_name(*pack) + ": no view " + std::to_string(index));
  *out_name = pack->views.views[index].name.c_str();
  return LIMNER_OK;
}

limner_status limner_apply_view(limner_renderer* r, const limner_pack* pack, const char* name,
                                uint32_t* out_missing_objects) {
  if (!r || !r->impl || !pack || !name) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_apply_view: NULL argument");
  return guarded("limner_apply_view", [&] {
    if (limner_status st = readable_views(*pack); st != LIMNER_OK) return st;
    const limner::views::NamedView* view = pack->views.find(name);
    if (!view) {
      std::string names;
      for (const auto& v : pack->views.views) names += (names.empty() ? "" : ", ") + ("'" + v.name + "'");
      return fail(LIMNER_ERROR_NOT_FOUND, pack_name(*pack) + ": no view named '" + name + "' (the pack has " +
                                              (names.empty() ? "no views" : names) + ")");
    }
    uint32_t missing = 0;
    if (limner::Status s = limner::rt::apply_view(*view, pack, r, r->defaults, missing); !s) return fail(s.error());
    if (out_missing_objects) *out_missing_objects = missing;
    return LIMNER_OK;
  });
}

limner_status limner_save_view(limner_pack* pack, const limner_renderer* r, const char* name) {
  if (!pack || !r || !r->impl || !name) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_save_view: NULL argument");
  return guarded("limner_save_view", [&] {
    if (limner_status st = savable(*pack, "limner_save_view"); st != LIMNER_OK) return st;
    limner::views::ViewSet set = pack->views;
    if (std::string why = limner::views::check_new_name(set, name); !why.empty())
      return fail(LIMNER_ERROR_INVALID_ARGUMENT, why);
    set.views.push_back(limner::rt::capture_view(pack, r, r->defaults, name));
    return save(*pack, set);
  });
}

limner_status limner_remove_view(limner_pack* pack, const char* name) {
  if (!pack || !name) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_remove_view: NULL argument");
  return guarded("limner_remove_view", [&] {
    if (limner_status st = savable(*pack, "limner_remove_view"); st != LIMNER_OK) return st;
    limner::views::ViewSet set = pack->views;
    const size_t before = set.views.size();
    std::erase_if(set.views, [&](const limner::views::NamedView& v) { return v.name == name; });
    if (set.views.size() == before)
      return fail(LIMNER_ERROR_NOT_FOUND, pack_name(*pack) + ": no view named '" + name + "'");
    return save(*pack, set);
  });
}

limner_status limner_rename_view(limner_pack* pack, const char* name, const char* new_name) {
  if (!pack || !name || !new_name) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_rename_view: NULL argument");
  return guarded("limner_rename_view", [&] {
    if (limner_status st = savable(*pack, "limner_rename_view"); st != LIMNER_OK) return st;
    limner::views::ViewSet set = pack->views;
    limner::views::NamedView* v = set.find(name);
    if (!v) return fail(LIMNER_ERROR_NOT_FOUND, pack_name(*pack) + ": no view named '" + name + "'");
    if (std::string why = limner::views::check_new_name(set, new_name); !why.empty())
      return fail(LIMNER_ERROR_INVALID_ARGUMENT, why);
    v->name = new_name;
    return save(*pack, set);
  });
}

limner_status limner_save_look(limner_pack* pack, limner_renderer* r) {
  if (!pack || !r || !r->impl) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_save_look: NULL argument");
  return guarded("limner_save_look", [&] {
    if (!pack->opened) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_save_look: the pack was opened from memory");
    if (limner::Status s = limner::rt::save_look(pack->reader, *pack->opened, r); !s) return fail(s.error());
    // What OBJS now holds is what later views differ from (cutaway is not in OBJS).
    for (size_t i = 0; i < r->defaults.size(); ++i) {
      const int cutaway = r->defaults[i].cutaway;
      r->defaults[i] = r->impl->params[i];
      r->defaults[i].cutaway = cutaway;
    }
    return reopen(*pack);
  });
}

limner_status limner_camera_orbit(const limner_pack* pack, const limner_camera* camera, float* out_yaw,
                                  float* out_pitch, float* out_distance) {
  if (!pack || !camera || !out_yaw || !out_pitch || !out_distance)
    return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_camera_orbit: NULL argument");
  limner::rt::orbit_of_camera(pack, *camera, *out_yaw, *out_pitch, *out_distance);
  return LIMNER_OK;
}

}  // extern "C"

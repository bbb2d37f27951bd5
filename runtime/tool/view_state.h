// Named views (VIEW sections) between the pack and a renderer: capture the renderer's state as a
// view, apply a view, and save views or the look (OBJS, OTFN) back into the pack safely.
#pragma once

#include <string>
#include <vector>

#include "limner/limner.h"
#include "limner/pack.h"
#include "limner/pack_rewrite.h"
#include "limner/view_section.h"

namespace limner::play {

// Every object's parameters as the renderer had them before any edit: what a view's overrides
// differ from.
std::vector<limner_object_params> object_defaults(const limner_renderer* r);

// The renderer's whole view state; objects only where they differ from `defaults`.
views::NamedView capture_view(const limner_pack* pack, const limner_renderer* r,
                              const std::vector<limner_object_params>& defaults, const std::string& name);

// Sets everything the view records; objects first reset to `defaults`. Objects the pack lacks
// are skipped with a warning on stderr (a rebake may have removed them). False: message printed.
bool apply_view(const views::NamedView& view, const limner_pack* pack, limner_renderer* r,
                const std::vector<limner_object_params>& defaults);

// The orbit angles that look at the volume centre as `camera` does (for turntables and the window).
void orbit_of_camera(const limner_pack* pack, const limner_camera& camera, float& yaw, float& pitch, float& distance);

// A pack opened for saving: its reader, its views and the fingerprint of the file at open.
struct SavablePack {
  PackReader reader;
  PackFingerprint opened;
  views::ViewSet views;
};
Result<SavablePack> open_savable(const std::string& path);

// Writes `views` as the pack's VIEW section (every other section copied byte for byte).
Status save_views(const SavablePack& pack, const views::ViewSet& views);
// Writes the renderer's object parameters and opacity tables into OBJS and OTFN.
Status save_look(const SavablePack& pack, const limner_renderer* r);

}  // namespace limner::play

// The bake recipe: a JSON file naming a volume, its labels and the objects to illustrate.
// Reference with a full example: docs/pipeline.md. Parsing validates everything that can be
// checked without reading the volumes (types, ranges, unknown keys, files exist) and reports
// ALL problems at once, each prefixed by its JSON path ("objects[3].example: file not found: ...").
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "limner/pack_format.h"
#include "limner/result.h"
#include "limner/view_section.h"
#include "limner/volume.h"

namespace limner {

// Where an object's 3D texture sample comes from.
struct SampleSpec {
  enum class Kind {
    automatic,  // "auto": largest box inside the object's own region, picked by statistics
    label,      // {"label": n}: largest box inside the region of label n of the sample volume
    box,        // {"box": [x,y,z,w,h,d]}: exactly this box
  };
  Kind kind = Kind::automatic;
  // What the texture's structure comes from (docs/solid.md):
  enum class Source {
    automatic,  // "auto": the example's solid where the scalar scan's region has no contrast of its own
                // (texture_contrast), else the solid guided by the scan; a colour sample's own texture
    scan,       // the scan's sample, recoloured from the example (the paper's method); a given box or label
    example,    // "example": a solid synthesized from the example alone
    guided,     // {"guided": true, ...}: a solid from the example, guided by the scan's sample
  };
  Source source = Source::automatic;
  std::string volume;  // absolute path; empty = the recipe's volume
  std::string labels;  // absolute path; empty = the recipe's labels (Kind::label with another volume)
  int32_t label = 0;
  Box box;
};

// A 2D example illustration for colour transfer.
struct ExampleSpec {
  std::string image;                       // absolute path
  std::optional<std::array<int, 4>> crop;  // x, y, w, h in pixels
  std::string mask;                        // absolute path of a mask image; empty = none
  float pixel_mm = 0;                      // how large one example pixel appears on the object; 0 = chosen by the bake
};

struct ObjectSpec {
  std::string name;
  std::vector<int32_t> labels;  // source labels grouped into this object (segmented recipes)
  bool by_value_range = false;  // unsegmented recipes: the object is values in [lo, hi]
  float value_lo = 0, value_hi = 0;
  SampleSpec sample;
  std::optional<ExampleSpec> example;  // none: the sample's own colours/greys (paper Fig. 9a)
  int cube_size = 16;
  float render_scale = 0;  // voxels per cube edge; 0 = chosen by the bake (effective_render_scale)
  float ambient = 0.35f, diffuse = 0.65f;
  std::array<float, 3> silhouette_rgb{0, 0, 0};
  float silhouette_strength = 0;
  float opacity = 1;
  bool visible = true;
  std::string cubes_from_pack;  // absolute path; empty = bake the cubes
  std::string cubes_from_name;
  // Canonical JSON of the fields that determine the cubes (sample, example, cube size, labels),
  // hashed with the input files for rebake reuse. Render parameters are not part of it.
  std::string cube_settings_json;
};

struct RecipeSettings {
  uint64_t seed = 1;
  std::string edges = "volumes";  // Wang cube edge handling (paper 4.2): "volumes", "factor" or "none"
  float threshold = 0.05f;        // colour cluster fit threshold, in (0,1)
  int max_clusters = 6;           // colour clusters per fit, 1..12 (bake time grows fast with it)
  int example_pixels = 65536;     // examples are subsampled to at most this many pixels (shrink_example)
  int colours = 3;                // Wang cube colours per axis of every set and the shared tiling:
                                  // 2 (16 cubes, the paper's minimum) .. 4; 3 (81) repeats visibly less.
                                  // Unset, 3 unless the atlas would exceed kPortable3DTextureSize, then 2
  int opacity_entries = 256;      // entries of each object's opacity table (OTFN); a render
                                  // setting, so not part of settings_json (the cubes' hash)
  pack::Codec compression = pack::kCodecZstd;
};

struct Recipe {
  std::string path;    // the recipe file ("" when parsed from text)
  std::string volume;  // absolute
  std::string labels;  // absolute; empty = unsegmented
  std::vector<ObjectSpec> objects;
  RecipeSettings settings;
  std::vector<views::NamedView> views;  // "views": named views, the VIEW schema (SPEC.md "VIEW")
  std::string canonical_json;           // the parsed recipe re-serialised (stored in META)
  std::string settings_json;            // canonical JSON of `settings` (part of every object hash)
};

// Reads and validates a recipe file; paths resolve relative to its folder.
// Error (Errc::bad_input): every problem on its own line, each "<json path>: <problem>".
Result<Recipe> load_recipe(const std::string& path);
// Same, from text; relative paths resolve against base_dir; `origin` names it in messages.
Result<Recipe> parse_recipe(std::string_view json_text, const std::string& base_dir,
                            const std::string& origin = "recipe");

}  // namespace limner

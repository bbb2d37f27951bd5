/* Limner runtime: C API.
 *
 * Opaque handles with create/destroy pairs; every function that can fail returns a
 * limner_status (0 = LIMNER_OK) and leaves a one-line message for limner_last_error() (per
 * thread). No exceptions cross this API. Options and parameter structs are plain data:
 * zero-initialise them (= {0}) and set only what you need; zero fields mean "default".
 *
 * Coordinates: "world" space is millimetres. The volume box spans [0, dims * spacing]; the
 * centre of voxel (i, j, k) is at ((i + 0.5) * spacing[0], (j + 0.5) * spacing[1], ...).
 *
 * GL: a renderer lives on the OpenGL context that is current when it is created (3.3 core or
 * newer; older contexts are refused). Every renderer call must happen with that context
 * current. limner_render draws into the currently bound draw framebuffer.
 */
#ifndef LIMNER_LIMNER_H
#define LIMNER_LIMNER_H

#include <stddef.h>
#include <stdint.h>

#include "limner/version.h"

/* The library is built with hidden visibility; only what is marked LIMNER_API is exported. */
#ifndef LIMNER_API
#if defined(__GNUC__) || defined(__clang__)
#define LIMNER_API __attribute__((visibility("default")))
#else
#define LIMNER_API
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* "MAJOR.MINOR.PATCH" of the runtime library that is running (LIMNER_VERSION_STRING is the
 * version of the headers). */
LIMNER_API const char* limner_version(void);
/* The same as MAJOR * 10000 + MINOR * 100 + PATCH (compare with LIMNER_VERSION_NUMBER). */
LIMNER_API uint32_t limner_version_number(void);

/* ---- Errors (values equal limner::Errc) ---- */
typedef enum limner_status {
  LIMNER_OK = 0,
  LIMNER_ERROR_IO = 1,
  LIMNER_ERROR_NOT_A_PACK = 2,
  LIMNER_ERROR_TRUNCATED = 3,
  LIMNER_ERROR_CORRUPT = 4,
  LIMNER_ERROR_CHECKSUM = 5,
  LIMNER_ERROR_UNSUPPORTED_VERSION = 6,
  LIMNER_ERROR_UNSUPPORTED_FEATURE = 7,
  LIMNER_ERROR_OUT_OF_MEMORY = 8,
  LIMNER_ERROR_INVALID_ARGUMENT = 9,
  LIMNER_ERROR_NOT_FOUND = 10,
  LIMNER_ERROR_BAD_INPUT = 11,
  LIMNER_ERROR_GL = 12,
  LIMNER_ERROR_CANCELLED = 13
} limner_status;

/* Short stable name of a status ("corrupt", "gl_error", ...). */
LIMNER_API const char* limner_status_string(limner_status status);
/* Message of the last failure on this thread ("" if none). Valid until the next failing call. */
LIMNER_API const char* limner_last_error(void);

/* ---- Packs ---- */
typedef struct limner_pack limner_pack;

/* Opens (memory-maps) a pack and checks its header and section table. */
LIMNER_API limner_status limner_pack_open(const char* path, limner_pack** out_pack);
/* Same over caller-owned bytes that stay alive and unchanged until limner_pack_close. */
LIMNER_API limner_status limner_pack_open_memory(const void* data, size_t size, limner_pack** out_pack);
LIMNER_API void limner_pack_close(limner_pack* pack); /* NULL is fine */

typedef struct limner_volume_info {
  uint32_t dims[3];
  float spacing[3];      /* mm per voxel */
  float value_range[2];  /* data min / max */
  uint32_t element_type; /* 1 u8, 2 u16, 6 f32 (limner::pack::ElementType) */
  int has_mask;          /* 1: segmented (MASK section); 0: objects select by value range */
} limner_volume_info;
LIMNER_API limner_status limner_pack_volume_info(const limner_pack* pack, limner_volume_info* out_info);

typedef struct limner_object_info {
  char name[48];
  uint32_t label; /* mask label */
  uint32_t flags; /* limner::pack::ObjectFlags: 1 visible, 2 by value range, 4 has cubes */
  float value_min, value_max;
  uint32_t atlas_set, cube_size, opacity_tf;
} limner_object_info;
/* Number of objects (OBJS records); 0 if the pack has none. A pack whose OBJS is unsound does not open. */
LIMNER_API uint32_t limner_pack_object_count(const limner_pack* pack);
LIMNER_API limner_status limner_pack_object_info(const limner_pack* pack, uint32_t index, limner_object_info* out_info);
/* Index of the object named `name`, or -1. */
LIMNER_API int32_t limner_pack_find_object(const limner_pack* pack, const char* name);

/* ---- Renderer ---- */
typedef struct limner_renderer limner_renderer;

typedef struct limner_renderer_options {
  float sample_distance; /* ray step in voxels; 0 = 0.5 */
  uint32_t brick_size;   /* edge of the empty-space bricks in voxels: 0 = the pack's (BRCK), else a multiple of it */
  uint32_t flags;        /* 0; other values are reserved for the project's measurements */
} limner_renderer_options;

/* Uploads the pack to GL on the current context (verifying section checksums). The pack may be
 * closed afterwards. options may be NULL. Refuses a context older than OpenGL 3.3. */
LIMNER_API limner_status limner_renderer_create(const limner_pack* pack, const limner_renderer_options* options,
                                                limner_renderer** out_renderer);
LIMNER_API void limner_renderer_destroy(limner_renderer* renderer); /* with its context current; NULL is fine */

typedef enum limner_mode { LIMNER_MODE_SLICE = 0, LIMNER_MODE_VOLUME = 1 } limner_mode;
LIMNER_API limner_status limner_set_mode(limner_renderer* renderer, limner_mode mode);

/* Perspective camera for volume mode (world space). fov_y_degrees 0 = 30. */
typedef struct limner_camera {
  float eye[3];
  float target[3];
  float up[3]; /* zero = +z */
  float fov_y_degrees;
} limner_camera;
LIMNER_API limner_status limner_set_camera(limner_renderer* renderer, const limner_camera* camera);
LIMNER_API limner_status limner_get_camera(const limner_renderer* renderer, limner_camera* out_camera);
/* Orbit around the volume centre: yaw about +z and pitch above the xy plane (degrees), distance
 * in multiples of the distance that frames the whole volume (0 = 1). */
LIMNER_API limner_status limner_set_orbit(limner_renderer* renderer, float yaw_degrees, float pitch_degrees,
                                          float distance_scale);

/* Slice plane (world space). The normal need not be unit length. */
LIMNER_API limner_status limner_set_plane(limner_renderer* renderer, const float point[3], const float normal[3]);
/* Axis-aligned plane: axis 0 = x (sagittal), 1 = y (coronal), 2 = z (axial); position is a
 * fraction 0..1 of the volume extent along that axis. */
LIMNER_API limner_status limner_set_plane_axis(limner_renderer* renderer, int axis, float position);
LIMNER_API limner_status limner_get_plane(const limner_renderer* renderer, float out_point[3], float out_normal[3]);
/* Slice view: the plane seen face on, zoom 1 frames the whole volume; pan in mm along the image
 * axes; rotation of the image about the plane normal in degrees. */
LIMNER_API limner_status limner_set_slice_view(limner_renderer* renderer, float pan_x, float pan_y, float zoom,
                                               float rotation_degrees);

LIMNER_API limner_status limner_set_sample_distance(limner_renderer* renderer, float voxels);
/* Direction towards the light. view_relative 1: in camera space (x right, y up, z towards the
 * viewer); 0: world space. Default (-0.4, 0.6, 1) view relative. */
LIMNER_API limner_status limner_set_light(limner_renderer* renderer, const float direction[3], int view_relative);
/* Colour behind the volume (straight RGBA, 0..1). Default opaque black. */
LIMNER_API limner_status limner_set_background(limner_renderer* renderer, const float rgba[4]);

/* Per-object parameters (paper 5.2: render scale, two lighting weights, silhouette). */
typedef struct limner_object_params {
  int visible;
  float opacity;             /* multiplier of the object's opacity transfer function */
  float render_scale;        /* lookup units (voxels; mean voxel edges if metric) per cube edge */
  float ambient;             /* lighting weight 1 */
  float diffuse;             /* lighting weight 2 */
  float silhouette_rgb[3];   /* 0..1 */
  float silhouette_strength; /* 0 = none, 1 = full */
  int cutaway;               /* 1: the cutaway ellipsoid removes this object */
} limner_object_params;
LIMNER_API uint32_t limner_renderer_object_count(const limner_renderer* renderer);
LIMNER_API limner_status limner_get_object_params(const limner_renderer* renderer, uint32_t object,
                                                  limner_object_params* out_params);
LIMNER_API limner_status limner_set_object_params(limner_renderer* renderer, uint32_t object,
                                                  const limner_object_params* params);
/* Replaces opacity table `table` (entries for normalised values 0..1; for a 2D table,
 * entries x gradient bins, value fastest). count must equal the table's size. */
LIMNER_API limner_status limner_set_opacity_table(limner_renderer* renderer, uint32_t table, const float* values,
                                                  size_t count);
/* Size of one opacity table: entries and gradient bins (1 for a 1D table), and table count. */
LIMNER_API limner_status limner_get_opacity_table_shape(const limner_renderer* renderer, uint32_t* entries,
                                                        uint32_t* gradient_bins, uint32_t* tables);

/* Cutaways (volume mode). Up to 4 clip planes remove everything on the side the normal points
 * to; the ellipsoid removes objects with cutaway = 1 inside it, fading over `falloff` (a fraction
 * of the radii) outside its surface. */
enum { LIMNER_MAX_CLIP_PLANES = 4 };
LIMNER_API limner_status limner_set_clip_plane(limner_renderer* renderer, int slot, const float point[3],
                                               const float normal[3], int enabled);
LIMNER_API limner_status limner_set_cutaway_ellipsoid(limner_renderer* renderer, const float center[3],
                                                      const float radii[3], float falloff, int enabled);

/* The view state as the renderer holds it, for saving a view (limner-play views, VIEW sections):
 * setting back what these return reproduces the same frame. */
LIMNER_API limner_status limner_get_mode(const limner_renderer* renderer, limner_mode* out_mode);
LIMNER_API limner_status limner_get_slice_view(const limner_renderer* renderer, float* out_pan_x, float* out_pan_y,
                                               float* out_zoom, float* out_rotation_degrees);
LIMNER_API limner_status limner_get_sample_distance(const limner_renderer* renderer, float* out_voxels);
LIMNER_API limner_status limner_get_light(const limner_renderer* renderer, float out_direction[3],
                                          int* out_view_relative);
LIMNER_API limner_status limner_get_background(const limner_renderer* renderer, float out_rgba[4]);
LIMNER_API limner_status limner_get_clip_plane(const limner_renderer* renderer, int slot, float out_point[3],
                                               float out_normal[3], int* out_enabled);
LIMNER_API limner_status limner_get_cutaway_ellipsoid(const limner_renderer* renderer, float out_center[3],
                                                      float out_radii[3], float* out_falloff, int* out_enabled);
/* Copies opacity table `table` (as limner_set_opacity_table takes it); count must equal its size. */
LIMNER_API limner_status limner_get_opacity_table(const limner_renderer* renderer, uint32_t table, float* out_values,
                                                  size_t count);

/* ---- Named views (the VIEW section: lessons saved with `limner-play views` or the viewer) ----
 * A pack whose VIEW section breaks the schema (format/SPEC.md "VIEW") still opens and renders;
 * these calls then fail with LIMNER_ERROR_BAD_INPUT, naming the JSON path. */
LIMNER_API limner_status limner_pack_view_count(const limner_pack* pack, uint32_t* out_count);
/* The name of view `index` (UTF-8), valid until the pack is closed or saved into. */
LIMNER_API limner_status limner_pack_view_name(const limner_pack* pack, uint32_t index, const char** out_name);
/* Sets everything view `name` records: mode, camera (or orbit), plane, slice view, clip planes,
 * cutaway ellipsoid, light, background, sample distance and object parameters (every object
 * first back to its parameters when the renderer was created, or last saved by limner_save_look).
 * Overrides of objects the pack no longer has are skipped and counted in out_missing_objects
 * (may be NULL). LIMNER_ERROR_NOT_FOUND, naming the pack's views, when it has no such view. */
LIMNER_API limner_status limner_apply_view(limner_renderer* renderer, const limner_pack* pack, const char* name,
                                           uint32_t* out_missing_objects);
/* Saves the renderer's state as a new view `name` (1..63 bytes of UTF-8, not yet a view) into the
 * pack's file, safely: a new pack beside it, every other section copied byte for byte, validated,
 * then renamed over the old one; refused when the file changed since it was opened and for packs
 * opened from memory. The pack then reads the new file. */
LIMNER_API limner_status limner_save_view(limner_pack* pack, const limner_renderer* renderer, const char* name);
/* Removes view `name` from the pack's file, saving as limner_save_view does. */
LIMNER_API limner_status limner_remove_view(limner_pack* pack, const char* name);
/* Renames view `name` to `new_name` (a name limner_save_view would take), saving likewise. */
LIMNER_API limner_status limner_rename_view(limner_pack* pack, const char* name, const char* new_name);
/* Saves the renderer's object parameters and opacity tables into the pack's OBJS and OTFN, as
 * limner_save_view saves; they become what views reset objects to. */
LIMNER_API limner_status limner_save_look(limner_pack* pack, limner_renderer* renderer);
/* The orbit (limner_set_orbit's yaw, pitch and distance scale) of a camera: its direction from
 * the volume centre and its distance over the one that frames the volume. */
LIMNER_API limner_status limner_camera_orbit(const limner_pack* pack, const limner_camera* camera, float* out_yaw,
                                             float* out_pitch, float* out_distance);

/* Draws one frame of width x height pixels into the bound draw framebuffer (viewport 0,0,w,h). */
LIMNER_API limner_status limner_render(limner_renderer* renderer, int width, int height);

/* GPU texture memory the renderer allocated, section by section, in bytes. */
typedef struct limner_memory_report {
  uint64_t volume;    /* SVOL scalar texture */
  uint64_t gradients; /* shading gradients: GRAD, or derived at the first volume frame (0 until then) */
  uint64_t labels;    /* MASK densified to object indices, or the BNDY boundary field (2 bytes a voxel) */
  uint64_t tiling;    /* TILE */
  uint64_t atlas;     /* ATLS */
  uint64_t objects;   /* OBJS uniform block */
  uint64_t opacity;   /* OTFN */
  uint64_t bricks;    /* empty-space skipping grid + value lookup */
  uint64_t total;
  /* What the textures would take without Wang cubes: one full-resolution RGBA8 3D texture per
   * distinct textured cube set (paper 5.3), and the atlas's share of that. */
  uint64_t full_textures;
  uint32_t textured_sets;
} limner_memory_report;
LIMNER_API limner_status limner_renderer_memory(const limner_renderer* renderer, limner_memory_report* out_report);

/* ---- Headless context (EGL, Mesa surfaceless; llvmpipe without a GPU) ----
 * Creates an OpenGL 3.3 core context with an RGBA8 framebuffer object of width x height, makes
 * it current on this thread and binds the framebuffer. */
typedef struct limner_headless limner_headless;
LIMNER_API limner_status limner_headless_create(int width, int height, limner_headless** out_headless);
LIMNER_API limner_status limner_headless_resize(limner_headless* headless, int width, int height);
/* RGBA8 pixels, width * height * 4 bytes, first row = top of the image. Waits for the GPU. */
LIMNER_API limner_status limner_headless_read_rgba(limner_headless* headless, uint8_t* out_pixels);
/* "OpenGL 4.5 (Core Profile) Mesa ... | llvmpipe ..." */
LIMNER_API const char* limner_headless_description(const limner_headless* headless);
LIMNER_API void limner_headless_destroy(limner_headless* headless);

/* Writes RGBA8 pixels (first row = top) as PNG, atomically (temporary file, then rename). */
LIMNER_API limner_status limner_write_png(const char* path, int width, int height, const uint8_t* rgba);

#ifdef __cplusplus
}
#endif

#endif /* LIMNER_LIMNER_H */

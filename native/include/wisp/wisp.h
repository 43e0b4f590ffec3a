/*
 * wisp.h: procedural clouds and gas, ray marched.  The header is the manual.
 *
 * wisp models gas and clouds as density functions (Perry 2007 after Ebert et
 * al., "Texturing and Modeling: A Procedural Approach", 3rd ed., 2003),
 * renders them by ray marching with self-shadowing and shadows cast on solids,
 * bakes them into grids, and exports them to POV-Ray (df3 + .pov) and VDB.
 *
 * Conventions used throughout:
 * - Every fallible call returns a wisp_status; WISP_STATUS_OK is 0.  The
 *   detailed message ("scene.json: volumes[0].params.octaves: 40 is above the
 *   maximum 16") is kept per context and per calling thread, see
 *   wisp_context_last_error().
 * - Objects are opaque handles made by wisp_X_create() or a loader and freed by
 *   wisp_X_destroy(); destroying NULL is a no-op.  An object keeps a pointer to
 *   the context it was made from: destroy every object before its context.
 * - Build, commit, evaluate: setters validate cheaply, commit validates fully
 *   and precomputes; after commit an object is immutable and its evaluation
 *   calls are safe from any number of threads at once.
 * - World space is right-handed, Z up, metres (as Blender).  Colours are linear
 *   RGB floats.
 * - Sizes are size_t; every dimension product is overflow-checked.
 * - Every options, stats and record struct a caller fills or passes opens
 *   with `size_t size`, which the caller sets to sizeof the struct it was
 *   compiled with (the _default() functions do it).  A library newer than
 *   the caller's header reads only that many bytes and gives later fields
 *   their defaults; a size of 0, below the first version's or above this
 *   library's struct is refused with WISP_STATUS_INVALID_ARGUMENT and a
 *   message naming the struct.  New fields are only ever appended.
 * - Long calls take a wisp_progress_fn; returning false cancels the work and
 *   the call returns WISP_STATUS_CANCELLED, leaving no partial output.
 *
 * Thread safety: a context may be used by one thread at a time for calls that
 * create objects or change them.  Committed objects (noise, volume, scene,
 * grid, image) may be read from many threads at once, and calls on them that
 * fail at the same time in different threads each keep their own message.
 * Distinct contexts are fully independent.  The only global state is that
 * per-thread message store.
 */
#ifndef WISP_WISP_H
#define WISP_WISP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "wisp/version.h"

#if defined(WISP_STATIC)
#define WISP_API
#elif defined(WISP_BUILDING_LIBRARY)
#define WISP_API __attribute__((visibility("default")))
#else
#define WISP_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/* Status and version                                                        */
/* ------------------------------------------------------------------------ */

/* Pinned values: bindings rely on them. */
typedef enum wisp_status {
    WISP_STATUS_OK = 0,
    WISP_STATUS_INVALID_ARGUMENT = 1, /* a bad value, name, path or handle */
    WISP_STATUS_OUT_OF_MEMORY = 2,    /* allocation failed or would exceed limits */
    WISP_STATUS_IO = 3,               /* a file could not be read or written */
    WISP_STATUS_PARSE = 4,            /* a file's contents are malformed */
    WISP_STATUS_CANCELLED = 5,        /* the progress callback returned false */
    WISP_STATUS_UNSUPPORTED = 6,      /* a feature not built in (e.g. OpenVDB) */
    WISP_STATUS_INTERNAL = 7          /* a bug: please report it */
} wisp_status;

/* Static English text for a status; never NULL. */
WISP_API const char *wisp_status_string(wisp_status status);

/* major * 10000 + minor * 100 + patch, of the library actually loaded. */
WISP_API uint32_t wisp_version_number(void);
/* "major.minor.patch", static. */
WISP_API const char *wisp_version_string(void);

/* Progress callback: done runs from 0 to 1.  Return false to cancel.  It is
 * called from the thread that made the call, never concurrently. */
typedef bool (*wisp_progress_fn)(void *user, double done);

/* ------------------------------------------------------------------------ */
/* Context                                                                   */
/* ------------------------------------------------------------------------ */

typedef struct wisp_context wisp_context;

/* Log callback: level 0 info, 1 warning, 2 error; message is valid for the
 * duration of the call. */
typedef void (*wisp_log_fn)(void *user, int level, const char *message);

WISP_API wisp_status wisp_context_create(wisp_context **out);
WISP_API void wisp_context_destroy(wisp_context *ctx);
/* Threads used by bake and render; 0 (the default) means all cores. */
WISP_API wisp_status wisp_context_set_threads(wisp_context *ctx, int threads);
WISP_API int wisp_context_threads(const wisp_context *ctx);
WISP_API void wisp_context_set_log(wisp_context *ctx, wisp_log_fn fn, void *user);
/* The message of the last failed call on this context made by the calling
 * thread ("" if none): two threads failing at once each read their own.  A
 * thread keeps the messages of the 4 contexts it most recently failed on.
 * Owned by the library; valid until the calling thread's next call on the
 * context. */
WISP_API const char *wisp_context_last_error(const wisp_context *ctx);

/* ------------------------------------------------------------------------ */
/* Noise (layer 1): seeded, deterministic, pure after creation               */
/* ------------------------------------------------------------------------ */

typedef enum wisp_noise_basis {
    WISP_NOISE_IMPROVED = 0,   /* Perlin 2002 improved gradient noise, in [-1, 1] */
    WISP_NOISE_PERLIN1985 = 1, /* Perlin 1985 gradient noise, in [-1, 1] */
    WISP_NOISE_LATTICE = 2,    /* Ebert's 64^3 value lattice, trilinear, in [-1, 1], period 64 */
    WISP_NOISE_WORLEY_F1 = 3,  /* Worley 1996 cellular, distance to nearest feature, >= 0 */
    WISP_NOISE_WORLEY_F2F1 = 4 /* Worley cellular F2 - F1, >= 0 */
} wisp_noise_basis;

typedef enum wisp_noise_fractal {
    WISP_FRACTAL_NONE = 0,      /* the basis alone */
    WISP_FRACTAL_FBM = 1,       /* sum gain^i noise(lacunarity^i p) */
    WISP_FRACTAL_TURBULENCE = 2, /* Perlin turbulence: sum gain^i |noise(lacunarity^i p)| */
    /* The density models' fractals: as FBM and TURBULENCE, but each
     * octave's point is the last one scaled by lacunarity, turned by a fixed
     * rotation and shifted, p_0 = R p + o, p_{i+1} = R (lacunarity p_i) + o,
     * so lattice creases do not line up (docs/noise.md).  The "gas" and
     * "cloud" models evaluate exactly these, bit for bit, at their noise
     * coordinates (docs/models.md). */
    WISP_FRACTAL_FBM_ROTATED = 3,
    WISP_FRACTAL_TURBULENCE_ROTATED = 4
} wisp_noise_fractal;

typedef struct wisp_noise_desc {
    size_t size;      /* sizeof(wisp_noise_desc), set by wisp_noise_desc_default */
    wisp_noise_basis basis;
    wisp_noise_fractal fractal;
    uint32_t seed;
    float octaves;    /* 0 < octaves <= 16; a fractional last octave is blended */
    float lacunarity; /* frequency ratio between octaves, > 0 (usually 2) */
    float gain;       /* amplitude ratio between octaves, > 0 (usually 0.5) */
} wisp_noise_desc;

typedef struct wisp_noise wisp_noise;

/* Fills desc with the defaults: size, improved, no fractal, seed 0, 6 octaves,
 * lacunarity 2, gain 0.5. */
WISP_API void wisp_noise_desc_default(wisp_noise_desc *desc);
/* Validates desc and builds its tables (about 1.1 MB, owned by *out; free
 * with wisp_noise_destroy).  A bad field gives WISP_STATUS_INVALID_ARGUMENT
 * and a message naming it ("noise desc: octaves: 20 is outside (0, 16]"),
 * *out = NULL.  Seed 0 with the improved basis is exactly Perlin's
 * reference (his permutation); other seeds shuffle it (docs/noise.md).
 * Values are deterministic for a given seed, point and build. */
WISP_API wisp_status wisp_noise_create(wisp_context *ctx, const wisp_noise_desc *desc,
                                       wisp_noise **out);
WISP_API void wisp_noise_destroy(wisp_noise *noise);
/* One point; non-finite coordinates read as 0; the result is always
 * finite.  fBm of a basis in [-1, 1] lies within +-sum gain^i; turbulence is
 * >= 0.  Thread-safe. */
WISP_API float wisp_noise_eval(const wisp_noise *noise, float x, float y, float z);
/* n points given as three arrays; out[i] is bit-identical to
 * wisp_noise_eval(noise, x[i], y[i], z[i]).  Thread-safe. */
WISP_API void wisp_noise_eval_batch(const wisp_noise *noise, size_t n, const float *x,
                                    const float *y, const float *z, float *out);
/* A box of points at a step: nx * ny * nz values at the points
 * (origin[0] + (float)i step[0], origin[1] + (float)j step[1],
 * origin[2] + (float)k step[2]), each coordinate one float multiply and one
 * add, written to out[(k ny + j) nx + i] (x fastest; out holds nx ny nz
 * floats).  Each value is bit-identical to wisp_noise_eval_batch (and
 * wisp_noise_eval) at that point; for the unrotated fractals of improved
 * noise it is computed faster, each axis's lattice work shared along the
 * box (docs/noise.md, "Grid form").  Any size may be 0 (nothing written).
 * WISP_STATUS_INVALID_ARGUMENT, with nothing written, for a NULL pointer or
 * a count nx ny nz that overflows size_t.  Thread-safe. */
WISP_API wisp_status wisp_noise_eval_grid(const wisp_noise *noise, const float origin[3],
                                          const float step[3], size_t nx, size_t ny, size_t nz,
                                          float *out);

/* ------------------------------------------------------------------------ */
/* 2D procedural textures (layer 2)                                          */
/* ------------------------------------------------------------------------ */

/* Figure 2.1: n x n checker over the unit square (s, t), colours c1 where
 * (floor(n s) + floor(n t)) is even, c2 otherwise.  rgb_out gets 3 floats. */
WISP_API void wisp_texture_checker(float s, float t, float n, const float c1[3],
                                   const float c2[3], float rgb_out[3]);

/* Figure 2.2: Gardner's (1985) sine-sum cloud texture as Peachey presents it
 * in Texturing and Modeling ch. 2.  seed shifts the phases, coverage in [0, 1]
 * sets how much sky is cloud.  Colour blends sky into cloud.  Two forms:
 * WISP_GARDNER_PERIODIC, a product of two sums of sines at doubling
 * frequencies (exactly periodic, period 2 / frequency), and
 * WISP_GARDNER_PEACHEY, Peachey's cloud-plane shader: a sum of per-term
 * products, amplitude 0.707 a term, irregular frequency ratios and different
 * x and y frequencies, so the pattern never repeats. */
typedef enum wisp_gardner_form {
    WISP_GARDNER_PERIODIC = 0,
    WISP_GARDNER_PEACHEY = 1
} wisp_gardner_form;

typedef struct wisp_gardner_desc {
    size_t size;        /* sizeof(wisp_gardner_desc), set by wisp_gardner_desc_default */
    uint32_t seed;
    int terms;          /* sine terms per axis, 1..16 (default 7) */
    float frequency;    /* base frequency in cycles per unit (s, t) (default 2) */
    float coverage;     /* 0..1 (default 0.5) */
    float sharpness;    /* 0..1 edge sharpness (default 0.4) */
    float sky[3];       /* default 0.32 0.52 0.86 */
    float cloud[3];     /* default 1 1 1 */
    int form;           /* wisp_gardner_form (default WISP_GARDNER_PERIODIC) */
} wisp_gardner_desc;

/* Fills desc with the defaults above, size included. */
WISP_API void wisp_gardner_desc_default(wisp_gardner_desc *desc);
/* The colour at (s, t) (any real values; the periodic form has period
 * 2 / frequency in s and t, so the default tiles the unit square seamlessly;
 * the Peachey form has no period) into
 * rgb_out[3]: sky + c (cloud - sky) with cloud fraction c in [0, 1].  The
 * mean of c over the sky is close to coverage (within about 0.05).  Fields
 * out of range are clamped; desc NULL means the defaults, and so does a desc
 * whose size is not a known size of the struct (this call cannot fail; the
 * scene's wisp_scene_set_sky refuses it).  Thread-safe. */
WISP_API void wisp_texture_gardner(const wisp_gardner_desc *desc, float s, float t,
                                   float rgb_out[3]);

/* ------------------------------------------------------------------------ */
/* Density models and their parameter tables (layer 3)                       */
/* ------------------------------------------------------------------------ */

typedef enum wisp_param_type {
    WISP_PARAM_FLOAT = 0,
    WISP_PARAM_INT = 1,
    WISP_PARAM_BOOL = 2, /* 0 or 1 */
    /* an integer 0..max_value, each value a name (wisp_model_param_choice):
     * a scene file may give the name or the integer */
    WISP_PARAM_ENUM = 3
} wisp_param_type;

/* One row of a model's (or a phase function's) parameter table.  Strings
 * are static.  The caller sets size; the library writes only that many
 * bytes (size included, kept). */
typedef struct wisp_param_info {
    size_t size; /* the caller sets sizeof(wisp_param_info) */
    const char *name;
    wisp_param_type type;
    double default_value;
    double min_value;
    double max_value;
    const char *unit; /* "m", "1/m", "", ... */
    const char *help; /* one line */
} wisp_param_info;

/* Models: "uniform", "gas", "cloud", "grid", "cloud_layer" (docs/models.md gives each
 * model's equations and parameters).  The tables are static and may be
 * read from any thread. */
WISP_API size_t wisp_model_count(void);
/* Name and one-line description of model i (< wisp_model_count()), static;
 * NULL when i is out of range. */
WISP_API const char *wisp_model_name(size_t i);
WISP_API const char *wisp_model_help(size_t i);
/* What model i takes, as WISP_MODEL_* flags; 0 when i is out of range. */
enum {
    WISP_MODEL_TAKES_PRIMITIVES = 1, /* wisp_volume_add_primitive, a scene's "shape" */
    WISP_MODEL_TAKES_GRID = 2,       /* wisp_volume_set_grid and load_df3, a scene's "file" */
    WISP_MODEL_CACHEABLE = 4,        /* a render may bake it into a density cache */
    WISP_MODEL_TAKES_MAP = 8         /* wisp_volume_set_grid with a 2-D map (nz 1), a scene's
                                      * "weather_map": the cloud layer's coverage */
};
WISP_API unsigned wisp_model_flags(size_t i);
/* The number of parameters of a model; WISP_STATUS_INVALID_ARGUMENT for an
 * unknown model.  wisp_model_param_info copies row index (< count) of the
 * table; INVALID_ARGUMENT for an unknown model, index out of range, NULL
 * out or an out->size this library does not know (wisp.h, "Conventions").
 * Neither sets a context message (they take no context). */
WISP_API wisp_status wisp_model_param_count(const char *model, size_t *count);
WISP_API wisp_status wisp_model_param_info(const char *model, size_t index,
                                           wisp_param_info *out);
/* The name of value of parameter index of model, a WISP_PARAM_ENUM row
 * ("lattice" for the gas model's basis 2), static; NULL for an unknown
 * model, index, a row of another type or a value beyond max_value. */
WISP_API const char *wisp_model_param_choice(const char *model, size_t index, size_t value);

/* ------------------------------------------------------------------------ */
/* Phase functions                                                           */
/* ------------------------------------------------------------------------ */

/* The phase functions a volume's optics may name ("phase" in a scene file,
 * docs/rendering.md): isotropic, POV-Ray's Mie hazy, Mie murky, Rayleigh
 * and Henyey-Greenstein, a dual-lobe Henyey-Greenstein and Jendersie and
 * d'Eon's water-droplet fit.  k(alpha) follows POV-Ray: no 1/(4 pi), so
 * isotropic is 1; alpha is the cosine of the scattering angle (+1 looking
 * into the light).  The table is static and may be read from any thread;
 * none of these calls takes a context or sets a message. */
typedef struct wisp_phase_info {
    size_t size;        /* the caller sets sizeof(wisp_phase_info) */
    const char *name;   /* "hg": the scene file's name, static */
    const char *title;  /* "Henyey-Greenstein", static */
    const char *help;   /* one line with the formula's source, static */
    int pov_type;       /* POV-Ray's scattering type 1..5; 0 when POV-Ray has
                         * none (the export uses Henyey-Greenstein with the
                         * same mean cosine) */
    size_t param_count; /* parameters, read with wisp_phase_param_info */
} wisp_phase_info;

WISP_API size_t wisp_phase_count(void);
/* Row index (< wisp_phase_count()) into out; INVALID_ARGUMENT for an index
 * out of range, NULL out, or out->size smaller than this version's struct. */
WISP_API wisp_status wisp_phase_get_info(size_t index, wisp_phase_info *out);
/* Parameter param (< param_count) of phase index: name (the scene file's
 * key), default, range (WISP_PARAM_FLOAT; an open bound, like g's -1 and 1,
 * is itself outside the range), unit and help. */
WISP_API wisp_status wisp_phase_param_info(size_t index, size_t param, wisp_param_info *out);
/* k(alpha) of phase index with its parameters params[0..nparams) (nparams
 * must be its param_count; NULL with 0 for none), into *k.
 * INVALID_ARGUMENT for a bad index, count, a parameter outside its range
 * or alpha outside [-1, 1]. */
WISP_API wisp_status wisp_phase_eval(size_t index, const double *params, size_t nparams,
                                     double alpha, double *k);

/* The optics' defaults: one row per key of a volume's "optics" in a scene
 * file (docs/scene-format.md), read by the faces instead of retyping them.
 * default_value is what a scene file without the key gets (every channel);
 * artist_default what the Blender panel starts a new volume with.  Static;
 * no context. */
typedef struct wisp_optics_info {
    size_t size;           /* the caller sets sizeof(wisp_optics_info) */
    const char *name;      /* "absorption", static */
    double default_value;
    double artist_default;
    double min_value, max_value;
    const char *unit, *help; /* static */
} wisp_optics_info;

WISP_API size_t wisp_optics_count(void);
/* Row index (< wisp_optics_count()) into out; INVALID_ARGUMENT for an index
 * out of range, NULL out or out->size below this version's. */
WISP_API wisp_status wisp_optics_get_info(size_t index, wisp_optics_info *out);
/* The phase function a volume without "phase" gets ("isotropic", artist 0)
 * or the Blender panel starts with ("hg", artist 1): a wisp_phase_* name,
 * with its parameters at the phase table's defaults.  Static. */
WISP_API const char *wisp_optics_default_phase(int artist);

/* Implicit macro-shape primitives (cloud model) and volume bounding shapes.
 * A primitive's type is its row in the primitive table
 * (wisp_primitive_kind_*); the enum names the rows every build has. */
typedef enum wisp_primitive_type {
    WISP_PRIM_SPHERE = 0,    /* center, radius */
    WISP_PRIM_ELLIPSOID = 1, /* center, radii */
    WISP_PRIM_BOX = 2,       /* min, max, rounding (radius of rounded edges, 0 = sharp) */
    WISP_PRIM_BLOB = 3       /* center, radius, strength: a metaball term */
} wisp_primitive_type;

typedef struct wisp_primitive {
    size_t size; /* sizeof(wisp_primitive) */
    wisp_primitive_type type;
    double center[3];
    double radius;
    double radii[3];
    double min[3];
    double max[3];
    double rounding;
    double strength;
} wisp_primitive;

/* The primitive table: one row per kind, in the order of
 * wisp_primitive_type.  Static, readable from any thread; none of these
 * calls takes a context or sets a message. */
typedef struct wisp_primitive_kind_info {
    size_t size;       /* the caller sets sizeof(wisp_primitive_kind_info) */
    const char *name;  /* "sphere": the scene file's "type", static */
    const char *title; /* "Sphere", static */
    const char *help;  /* one line, static */
    size_t key_count;  /* its keys beside "type", read with wisp_primitive_get_key */
} wisp_primitive_kind_info;

/* One key of a kind: the scene file's key and the wisp_primitive field of
 * the same name it fills. */
typedef struct wisp_primitive_key_info {
    size_t size;          /* the caller sets sizeof(wisp_primitive_key_info) */
    const char *name;     /* "radius", static */
    size_t components;    /* 1: a number (radius), 3: an [x, y, z] (center) */
    double default_value; /* of each component, when the scene file leaves it out */
    double min_value;     /* each component's range (-/+ infinity: none) */
    double max_value;
    int min_exclusive;    /* 1: min_value itself is refused (radius > 0) */
    const char *unit;     /* "metres" or "", static */
    const char *help;     /* one line, static */
} wisp_primitive_key_info;

WISP_API size_t wisp_primitive_kind_count(void);
/* Row index (< wisp_primitive_kind_count()) into out; INVALID_ARGUMENT for
 * an index out of range, NULL out, or out->size below this version's. */
WISP_API wisp_status wisp_primitive_kind_get_info(size_t index, wisp_primitive_kind_info *out);
/* Key key (< key_count) of kind index into out; INVALID_ARGUMENT as above.
 * Rules across keys (a box's max above its min, rounding at most half its
 * smallest side, a blob's strength not 0) are checked by
 * wisp_volume_add_primitive. */
WISP_API wisp_status wisp_primitive_get_key(size_t index, size_t key,
                                            wisp_primitive_key_info *out);

typedef enum wisp_bounds_shape {
    WISP_BOUNDS_BOX = 0,   /* the axis-aligned box min..max */
    WISP_BOUNDS_SPHERE = 1 /* the sphere inscribed in the box min..max */
} wisp_bounds_shape;

typedef struct wisp_volume wisp_volume;

/* A volume is one density model with its parameters, bounds, shapes and, for
 * "grid", its data.  Create, set, commit, then evaluate from any thread.
 * wisp_volume_create: every parameter at its default, bounds [-1,1]^3 box;
 * an unknown model fails with a message listing the models.  The volume
 * keeps ctx for its messages; destroy it before the context. */
WISP_API wisp_status wisp_volume_create(wisp_context *ctx, const char *model,
                                        wisp_volume **out);
WISP_API void wisp_volume_destroy(wisp_volume *volume);
WISP_API const char *wisp_volume_model(const wisp_volume *volume);
/* Sets a parameter by name; checks its range against the table.  Fails
 * (INVALID_ARGUMENT, message on the context) for an unknown name (the
 * message lists the model's parameters), NaN or infinity, a non-integer for
 * an int parameter, not 0/1 for a bool, a value outside [min, max] ("gas.
 * octaves: 40 is above the maximum 16"), or a committed volume.  The value
 * is unchanged on failure.  get_param reads the current value. */
WISP_API wisp_status wisp_volume_set_param(wisp_volume *volume, const char *name, double value);
WISP_API wisp_status wisp_volume_get_param(const wisp_volume *volume, const char *name,
                                           double *value);
/* World-space bounds (min < max on every axis) and their shape.  Density is 0
 * outside.  Default: the box [-1,1]^3. */
WISP_API wisp_status wisp_volume_set_bounds(wisp_volume *volume, const double min[3],
                                            const double max[3], wisp_bounds_shape shape);
WISP_API void wisp_volume_get_bounds(const wisp_volume *volume, double min[3], double max[3]);
/* Affine placement: m is the row-major 4x4 matrix (last row 0 0 0 1) taking
 * the volume's own frame to the world, world = m local.  Bounds, primitives,
 * grids and wisp_volume_density are in the own frame; renders evaluate the
 * model at m^-1 of each world point.  NULL or the identity: no transform
 * (the default).  Refused (INVALID_ARGUMENT, message naming the entry or the
 * property): a NaN or infinite entry, a last row other than 0 0 0 1, a
 * singular linear part (a scale of 0), or a committed volume.
 * wisp_volume_compose_transform builds m as Blender's matrix_world does:
 * scale, then rotation by XYZ Euler angles in degrees (about x, then y,
 * then z, fixed axes), then translation; any argument may be NULL. */
WISP_API wisp_status wisp_volume_set_transform(wisp_volume *volume, const double m[16]);
WISP_API void wisp_volume_get_transform(const wisp_volume *volume, double m[16]);
WISP_API void wisp_volume_compose_transform(const double translate[3], const double rotate_deg[3],
                                            const double scale[3], double m[16]);
/* The world axis-aligned box around the transformed bounds (the bounds
 * themselves without a transform). */
WISP_API void wisp_volume_get_world_bounds(const wisp_volume *volume, double min[3],
                                           double max[3]);
/* Cloud macro shape: appends a primitive (world space), copied.  Only the
 * "cloud" model takes primitives; a degenerate one (radius <= 0, min >= max,
 * NaN, rounding above half the smallest side) is refused.  A cloud with no
 * primitives uses one ellipsoid in the lower middle of its bounds. */
WISP_API wisp_status wisp_volume_add_primitive(wisp_volume *volume, const wisp_primitive *prim);
WISP_API size_t wisp_volume_primitive_count(const wisp_volume *volume);
/* Cloud types (docs/models.md, "Generated cloud types"): a type, a seed
 * and a size (w, d, h) in metres give a deterministic list of primitives
 * standing on the base plane z = center[2], centred on center[0..1].  The
 * primitives reach below the base; the cloud model's "base" cut at that
 * plane makes the bottom flat.  info: the type's name (the scene file's
 * "generate" value), help, default size and billow size (a fraction of h:
 * the noise scale a scene renders it with).  generate writes at most cap
 * primitives into out (NULL with cap 0 asks for the count) and the full
 * count into *count; INVALID_ARGUMENT for an unknown type or a size that
 * is not finite and > 0.  No context: the table is static. */
typedef struct wisp_cloud_type_info {
    size_t size; /* the caller sets sizeof(wisp_cloud_type_info) */
    const char *name;
    const char *help;
    double default_size[3];
    double billow;
} wisp_cloud_type_info;
WISP_API size_t wisp_cloud_type_count(void);
/* INVALID_ARGUMENT for an index out of range, NULL out or an out->size
 * this library does not know (nothing written). */
WISP_API wisp_status wisp_cloud_type_get_info(size_t index, wisp_cloud_type_info *out);
WISP_API wisp_status wisp_cloud_generate(const char *type, uint32_t seed, const double size[3],
                                         const double center[3], wisp_primitive *out, size_t cap,
                                         size_t *count);
/* The cloud model's parameters a scene file sets for a generated shape of
 * type and envelope size (NULL: the type's default size) where its
 * "params" do not name them (docs/models.md): with the billow size
 * b = billow size[2], frequency 2 / b (1/m), displacement 0.3 b (m) and
 * density 30 / b (1/m); the noise seed is the shape's seed.  Each out
 * pointer may be NULL.  INVALID_ARGUMENT for an unknown type or a size
 * that is not finite and > 0.  No context. */
WISP_API wisp_status wisp_cloud_type_params(const char *type, const double size[3],
                                            double *frequency, double *displacement,
                                            double *density);
/* The cloud model's "base" a scene file sets for a generated shape standing
 * on the plane z = base_z in bounds from min_z to max_z: the plane's
 * fraction (base_z - min_z) / (max_z - min_z) of their height when it lies
 * strictly inside them, else 0 (no cut; also for NaN or empty bounds). */
WISP_API double wisp_cloud_type_base(double base_z, double min_z, double max_z);
/* Grid model: copies an nx x ny x nz grid (x fastest) mapped onto the bounds.
 * Values must be finite and >= 0 (the message names the first bad index);
 * a zero dimension gives density 0 everywhere, as POV-Ray.  Sampling follows
 * POV-Ray 3.7's density_file exactly (parameter interpolate: 0 nearest, 1
 * trilinear with the last cell wrapping to the first; docs/models.md).
 * Model "cloud_layer" takes an nx x ny x 1 grid as its weather map
 * (coverage values, row 0 at the bounds' min y) in place of the procedural
 * one. */
WISP_API wisp_status wisp_volume_set_grid(wisp_volume *volume, size_t nx, size_t ny, size_t nz,
                                          const float *data);
/* Grid model: loads a df3 file, values integer / (2^bits - 1) as POV-Ray
 * reads them; the model's "density" parameter scales them to absolute
 * density (a df3 carries no scale of its own). */
WISP_API wisp_status wisp_volume_load_df3(wisp_volume *volume, const char *path);
/* Validates everything and precomputes; after this the volume is immutable
 * and setters return WISP_STATUS_INVALID_ARGUMENT. */
WISP_API wisp_status wisp_volume_commit(wisp_volume *volume);
/* Density at world point (x, y, z) and time t (seconds), >= 0 and finite,
 * in 1/m per unit of the volume's optical coefficients; 0 outside the
 * bounding shape.  The volume must be committed (returns 0 otherwise).
 * Thread-safe, allocation-free.  Coordinates are evaluated in float. */
WISP_API float wisp_volume_density(const wisp_volume *volume, double x, double y, double z,
                                   double t);
/* n points as three arrays; out[i] is bit-identical to
 * wisp_volume_density(volume, x[i], y[i], z[i], t).  Thread-safe. */
WISP_API void wisp_volume_density_batch(const wisp_volume *volume, size_t n, const float *x,
                                        const float *y, const float *z, float t, float *out);

/* ------------------------------------------------------------------------ */
/* Grids, baking and df3 files                                               */
/* ------------------------------------------------------------------------ */

typedef struct wisp_grid wisp_grid;

/* A dense float grid, x fastest: value(i,j,k) = data[i + nx (j + ny k)].
 * Voxel (i,j,k) covers [min + i*h, min + (i+1)*h) per axis, its sample at the
 * voxel centre.  wisp_grid_create gives zeros and bounds [0,1]^3; a zero
 * dimension is allowed (an empty grid).  A grid above wisp's allocation
 * limit (3/4 of physical memory, or the environment's WISP_MAX_ALLOC bytes)
 * or whose size overflows fails with WISP_STATUS_OUT_OF_MEMORY before
 * allocating, the message giving the bytes asked and the limit. */
WISP_API wisp_status wisp_grid_create(wisp_context *ctx, size_t nx, size_t ny, size_t nz,
                                      wisp_grid **out);
WISP_API void wisp_grid_destroy(wisp_grid *grid);
WISP_API void wisp_grid_dims(const wisp_grid *grid, size_t dims[3]);
/* World bounds the grid covers (set by bake; [0,1]^3 for a read df3). */
WISP_API void wisp_grid_bounds(const wisp_grid *grid, double min[3], double max[3]);
WISP_API void wisp_grid_set_bounds(wisp_grid *grid, const double min[3], const double max[3]);
/* The affine placement of the grid's bounds in the world (row-major 4x4,
 * world = m own, as wisp_volume_set_transform): the identity unless the
 * grid came from a .vdb whose transform rotates, shears or mirrors, or
 * from wisp_bake of a transformed volume; wisp_grid_write_vdb writes it
 * into the .vdb's transform.  set_transform: NULL or the identity clears
 * it; a non-affine or non-finite matrix is refused (INVALID_ARGUMENT). */
WISP_API void wisp_grid_get_transform(const wisp_grid *grid, double m[16]);
WISP_API wisp_status wisp_grid_set_transform(wisp_grid *grid, const double m[16]);
/* The grid's values; owned by the grid. */
WISP_API float *wisp_grid_data(wisp_grid *grid);
WISP_API const float *wisp_grid_data_const(const wisp_grid *grid);
/* Bytes that nx*ny*nz floats need, or 0 on overflow. */
WISP_API size_t wisp_grid_byte_size(size_t nx, size_t ny, size_t nz);
/* The grid size wisp bakes bounds min..max at for a resolution: res voxels
 * along the longest side, the others in proportion, floor(res * side /
 * longest + 0.5) (halves round up), at least 1; the POV-Ray export, the
 * pov37 density cache and the Blender add-on all size their grids so.
 * INVALID_ARGUMENT (no context, no message) for NULL pointers, res outside
 * 1..65535 or bounds not finite. */
WISP_API wisp_status wisp_grid_dims_for_res(const double min[3], const double max[3], int res,
                                            size_t dims[3]);
/* A name as it may appear in a file name and a POV-Ray string: ASCII
 * letters, digits, '-' and '_' kept, every other byte '_' (so a UTF-8
 * letter becomes one '_' per byte).  Writes at most len - 1 bytes and a
 * NUL into buf (len >= 1) and returns the length written; NULL or "" give
 * "" and 0, and the caller picks a fallback (the export writes
 * "volume<index>"). */
WISP_API size_t wisp_safe_name(const char *name, char *buf, size_t len);

/* Samples the volume's density at the centre of every voxel of an
 * nx x ny x nz grid over its bounds, at time t, with the context's threads.
 * Output is identical for any thread count.  The volume must be committed
 * and every axis at least 1.  progress (may be NULL) is called from the
 * calling thread only, with done rising from 0 to 1, at the start and after
 * every chunk of about 65536 voxels (so a cancel takes effect within
 * milliseconds to tens of milliseconds); returning false
 * stops the bake with WISP_STATUS_CANCELLED and *out = NULL.  The grid
 * (destroy with wisp_grid_destroy) has the volume's bounds. */
WISP_API wisp_status wisp_bake(const wisp_volume *volume, size_t nx, size_t ny, size_t nz,
                               double t, wisp_progress_fn progress, void *user,
                               wisp_grid **out);
/* The same into a caller-owned buffer of nx*ny*nz floats (e.g. numpy).  On
 * cancel the buffer is set to zeros (never half a grid). */
WISP_API wisp_status wisp_bake_into(const wisp_volume *volume, size_t nx, size_t ny, size_t nz,
                                    double t, wisp_progress_fn progress, void *user, float *out);

/* The same for z layers [z0, z1) only (0 <= z0 < z1 <= nz) of the
 * nx x ny x nz grid, into nx*ny*(z1-z0) caller-owned floats: bit for bit
 * the values wisp_bake puts in those layers (every voxel is computed from
 * its indices alone).  A brick of a split bake is such a slab. */
WISP_API wisp_status wisp_bake_slab(const wisp_volume *volume, size_t nx, size_t ny, size_t nz,
                                    size_t z0, size_t z1, double t, wisp_progress_fn progress,
                                    void *user, float *out);

/* A brick: one slab of z layers of a split bake (docs/scale-out.md), as a
 * wisp brick file holds it. */
typedef struct wisp_brick_info {
    size_t size;            /* the caller sets sizeof(wisp_brick_info), to write or to read */
    uint64_t source;        /* the caller's fingerprint of what was baked (scene and
                               volume); a merge takes only bricks of one source */
    int index, count;       /* brick index of count, 1 <= index <= count <= dims[2] */
    size_t dims[3];         /* the whole grid's voxels */
    size_t z0, z1;          /* the slab's z layers [z0, z1), as wisp_brick_range gives */
    double time;            /* the bake's time in seconds */
    double min[3], max[3];  /* the whole grid's bounds */
    char volume[64];        /* the volume's name and model (NUL-terminated) */
    char model[32];
} wisp_brick_info;

/* Brick index of count of a grid with nz z layers covers layers
 * [floor((index-1) nz / count), floor(index nz / count)).  Fails with
 * INVALID_ARGUMENT (message: the allowed range) unless 1 <= count <= nz and
 * 1 <= index <= count. */
WISP_API wisp_status wisp_brick_range(wisp_context *ctx, size_t nz, int index, int count,
                                      size_t *z0, size_t *z1);
/* Writes a brick file (little-endian header, the slab's floats, a hash of
 * them) atomically: temporary file, then rename.  data holds
 * dims[0]*dims[1]*(z1-z0) floats. */
WISP_API wisp_status wisp_brick_write(wisp_context *ctx, const char *path,
                                      const wisp_brick_info *info, const float *data);
/* Reads a brick file: *info its header; *slab (when slab is not NULL; destroy
 * with wisp_grid_destroy) a dims[0] x dims[1] x (z1-z0) grid with the whole
 * grid's bounds.  A file that is not a brick, is truncated or overlong,
 * whose fields are out of range or whose data does not match its hash is
 * WISP_STATUS_PARSE with a message naming the file; a missing one
 * WISP_STATUS_IO. */
WISP_API wisp_status wisp_brick_read(wisp_context *ctx, const char *path, wisp_brick_info *info,
                                     wisp_grid **slab);
/* Joins the bricks of one bake, given in any order, into the whole grid
 * (destroy with wisp_grid_destroy): the same bits and bounds wisp_bake
 * gives.  WISP_STATUS_PARSE naming the file for a brick that is missing,
 * given twice, of another bake (source, resolution, count, time, bounds or
 * volume differ) or unreadable as wisp_brick_read says.  *info (may be NULL)
 * gets the first brick's header. */
WISP_API wisp_status wisp_brick_merge(wisp_context *ctx, const char *const *paths, size_t count,
                                      wisp_brick_info *info, wisp_grid **out);

typedef struct wisp_df3_options {
    size_t size;   /* sizeof(wisp_df3_options), set by wisp_df3_options_default */
    int bits;      /* 8, 16 or 32 (default 16) */
    double scale;  /* density that the largest integer stands for; 0 = the grid's max
                      (or 1 if the grid is all zero).  Values above scale clip. */
    int pad;       /* zero voxels added on every side (default 0) */
} wisp_df3_options;

WISP_API void wisp_df3_options_default(wisp_df3_options *opt);
/* Writes a POV-Ray df3 (big-endian, x fastest) to a temporary file beside
 * path, then renames it over path: a failure never leaves a partial file.
 * opt NULL means wisp_df3_options_default.  Each voxel is written as
 * round(clamp(v / scale, 0, 1) (2^bits - 1)); sizes including the padding
 * must fit 16 bits (65535), else INVALID_ARGUMENT. */
WISP_API wisp_status wisp_grid_write_df3(const wisp_grid *grid, const char *path,
                                         const wisp_df3_options *opt);
/* Reads a df3 (8, 16 or 32 bits by its size) with values integer/max as
 * POV-Ray reads them; bounds [0,1]^3.  A file whose data is not exactly 1, 2
 * or 4 bytes per voxel (truncated, trailing bytes) or whose header is short
 * fails with WISP_STATUS_PARSE naming the file and the sizes; a missing file
 * with WISP_STATUS_IO.  Multiply by the scale it was written with to get
 * absolute density back. */
WISP_API wisp_status wisp_grid_read_df3(wisp_context *ctx, const char *path, wisp_grid **out);
/* Writes an OpenVDB file with one float grid "density", fog volume class.
 * Voxel i's value (sampled at its centre min + (i + 1/2) h) goes to the
 * OpenVDB voxel whose centre is that point: the transform scales by h, and
 * when the centres sit on whole multiples of h (bounds from a .vdb, or a
 * box at a multiple of h from the origin) the index of voxel i is
 * (min + (i + 1/2) h) / h with no translation, so OpenVDB's index i is at
 * world i h; otherwise the translation is min + h/2 and voxel i is index i.
 * Zeros are the background (inactive).  WISP_STATUS_UNSUPPORTED if built
 * without OpenVDB (see wisp_has_openvdb). */
WISP_API wisp_status wisp_grid_write_vdb(const wisp_grid *grid, const char *path);

/* Which grid of a .vdb to read, and how. */
typedef struct wisp_vdb_read_options {
    size_t size;          /* the caller sets sizeof(wisp_vdb_read_options) */
    const char *grid;     /* the grid's name; NULL or "" means "density" */
    int level_set_to_fog; /* 1: a level set is converted to a fog volume by OpenVDB's
                             tools::sdfToFogVolume (1 inside, 0 outside, a linear
                             ramp over the narrow band's inner half); 0: refused */
} wisp_vdb_read_options;

/* Reads one float grid of a .vdb: the dense block of its active voxels'
 * bounding box (inactive voxels inside it as the tree holds them), bounds
 * the block's voxel boxes in world space (OpenVDB's centres +- h/2 through
 * the grid's transform), sampled as OpenVDB samples it (docs/models.md:
 * trilinear tools::BoxSampler between the voxel centres, the background
 * beyond the block).  Bad input is WISP_STATUS_PARSE or INVALID_ARGUMENT
 * with a message naming the file and the grid: no float grid of that name
 * (the message lists the file's grids and their value types), two grids of
 * that name, a grid of another value type (vec3s, ...), a level set without
 * level_set_to_fog, no active voxels, a value or background below 0 or not
 * finite (with its OpenVDB index coordinates), a frustum or other non-affine
 * transform.  A rotated, sheared or mirrored affine transform is read:
 * the bounds are then in the grid's own frame (index times each index
 * axis's world length) and wisp_grid_get_transform places them.
 * opt NULL reads "density".  wisp_grid_read_vdb is the same with opt NULL. */
WISP_API wisp_status wisp_grid_read_vdb_grid(wisp_context *ctx, const char *path,
                                             const wisp_vdb_read_options *opt, wisp_grid **out);
WISP_API wisp_status wisp_grid_read_vdb(wisp_context *ctx, const char *path, wisp_grid **out);
WISP_API bool wisp_has_openvdb(void);

/* One grid of a .vdb file, as OpenVDB describes it (wisp_vdb_list_grids). */
typedef struct wisp_vdb_grid_info {
    size_t size; /* the caller sets sizeof(wisp_vdb_grid_info) in out[0] (see below) */
    char name[128];
    char value_type[32];  /* OpenVDB's name: "float", "double", "vec3s", "bool", ... */
    char grid_class[32];  /* "fog volume", "level set", "staggered" or "unknown" */
    uint64_t active_voxels; /* tiles counted by the voxels they cover */
    int empty;            /* no active voxels: the boxes below are all 0 */
    int index_min[3], index_max[3]; /* active voxels' index bounding box, inclusive */
    double world_min[3], world_max[3]; /* its voxel boxes (index -+ 1/2) in world space */
    double voxel_size[3]; /* world units per index unit on each axis */
    char transform[40];   /* OpenVDB's map type, e.g. "UniformScaleTranslateMap", "FrustumMap" */
    int affine;           /* 1: an affine map, matrix below; 0: frustum or other */
    int axis_aligned;     /* 1: affine with no rotation or shear (what wisp reads) */
    double matrix[16];    /* affine maps: index to world, row-major, column vectors:
                             world = M [i j k 1]^T (translation in the last column) */
    double background;    /* float and double grids; 0 otherwise */
} wisp_vdb_grid_info;

/* Describes every grid of a .vdb file, in file order: up to cap records into
 * out (may be NULL when cap is 0); *count gets the number of grids in the
 * file.  With cap > 0, out[0].size is the size of every record and so the
 * array's stride: each record written gets that many bytes, its size
 * field set to it; a size the library does not know is
 * WISP_STATUS_INVALID_ARGUMENT with a message.  An empty grid is described, not refused.  Bad files fail as
 * wisp_grid_read_vdb_grid does. */
WISP_API wisp_status wisp_vdb_list_grids(wisp_context *ctx, const char *path,
                                         wisp_vdb_grid_info *out, size_t cap, size_t *count);

/* Grid model: copies a wisp_grid's values and the way they are sampled (a
 * grid read from a .vdb samples as OpenVDB does, any other as POV-Ray reads
 * a df3; docs/models.md).  The bounds are not taken from the grid: set them
 * (wisp_volume_set_bounds; wisp_grid_bounds gives a .vdb's own). */
WISP_API wisp_status wisp_volume_set_grid_from(wisp_volume *volume, const wisp_grid *grid);

/* ------------------------------------------------------------------------ */
/* Scenes (layer 4): camera, lights, solids, volumes, background             */
/* ------------------------------------------------------------------------ */

typedef struct wisp_scene wisp_scene;

/* Reads a scene file (format: docs/scene-format.md).  Relative file names in
 * it are relative to the file's folder.  Errors name the file and JSON path.
 * Every volume is created and committed here (a grid's file is read), so a
 * loaded scene is complete and immutable; it may be read by many threads.
 * The reader is strict: unknown keys, wrong types, non-finite numbers,
 * negative colours and out-of-range values are errors.  Statuses:
 * WISP_STATUS_INVALID_ARGUMENT for a bad value or a missing/unusable file
 * (the scene itself or one it names), WISP_STATUS_PARSE for text that is not
 * JSON (the message gives line:column), WISP_STATUS_IO for a read error,
 * WISP_STATUS_OUT_OF_MEMORY.  On failure *out is NULL.  Destroy with
 * wisp_scene_destroy() before the context. */
WISP_API wisp_status wisp_scene_load(wisp_context *ctx, const char *path, wisp_scene **out);
/* wisp_scene_load for frame (>= 0) of a sequence: a grid volume whose
 * "file" holds a run of '#' reads that frame's file, the run replaced by
 * the frame number zero-padded to its width (cloud_####.vdb, frame 7:
 * cloud_0007.vdb); a missing frame file fails as a missing file does,
 * naming it.  The frame does not set the time (the caller's, e.g.
 * frame / fps). */
WISP_API wisp_status wisp_scene_load_frame(wisp_context *ctx, const char *path, long frame,
                                           wisp_scene **out);
/* The same from a NUL-terminated string; base_dir resolves relative files
 * (NULL = cwd); name is used in messages (NULL = "<string>"). */
WISP_API wisp_status wisp_scene_parse(wisp_context *ctx, const char *json, const char *base_dir,
                                      const char *name, wisp_scene **out);
WISP_API void wisp_scene_destroy(wisp_scene *scene);
/* Number of volumes, in file order (0 for NULL). */
WISP_API size_t wisp_scene_volume_count(const wisp_scene *scene);
/* Borrowed: owned by the scene, committed.  NULL when index is out of range. */
WISP_API const wisp_volume *wisp_scene_volume(const wisp_scene *scene, size_t index);
/* The volume's unique name ("volume<i>" unless the file names it); owned by
 * the scene; NULL when index is out of range. */
WISP_API const char *wisp_scene_volume_name(const wisp_scene *scene, size_t index);
/* Index of the volume called name; WISP_STATUS_INVALID_ARGUMENT if none (the
 * message on the scene's context lists the names there are). */
WISP_API wisp_status wisp_scene_find_volume(const wisp_scene *scene, const char *name,
                                            size_t *index);
/* The image size the scene asks for (default 640 x 360); 0 x 0 for NULL. */
WISP_API void wisp_scene_image_size(const wisp_scene *scene, size_t *width, size_t *height);
/* The seed of the path integrator's random streams (the scene's
 * march.seed): renders with two seeds measure its noise.  Not while the
 * scene is being rendered.  NULL scene: no-op. */
WISP_API void wisp_scene_set_seed(wisp_scene *scene, uint32_t seed);

typedef enum wisp_integrator {
    WISP_INTEGRATOR_SCENE = -1, /* as the scene file says */
    WISP_INTEGRATOR_EXACT = 0,  /* energy-conserving per-step integration */
    WISP_INTEGRATOR_POV37 = 1,  /* POV-Ray 3.7.0.10 media method 3, sample for sample */
    WISP_INTEGRATOR_PATH = 2    /* volumetric path tracing: every bounce, unbiased; the
                                 * reference the others are checked against */
} wisp_integrator;

/* Building a scene without a file.  wisp_scene_create makes an empty scene
 * with every setting at the scene file's default (docs/scene-format.md):
 * 640 x 360, 1 sample, the default sun, the default background, no
 * volumes and the placeholder camera (from the front, slightly above,
 * 6 m from the origin, fov 40; a builder scene is not framed for you).
 * Each setter replaces its part (add_volume and add_solid append); values
 * are checked as the reader checks the same keys (the reader calls the same
 * checks for the camera, the lights, the optics, the emission grid, the
 * march settings, the solids, the sky and the view; the image size is the
 * exception, whose file limits are 16384 a side and 4096 samples), a
 * failed call changes nothing and its message names the call and the field
 * ("wisp_scene_set_march: table_res: 1 is below the minimum 2").  The
 * descriptors' fields are named as the scene file's keys
 * (docs/scene-format.md).  wisp_scene_commit ends the building: only then
 * may the scene be rendered or exported, and after it every setter fails.
 * A scene from a file is committed when it loads. */
typedef struct wisp_camera_desc {
    size_t size;        /* sizeof(wisp_camera_desc), set by wisp_camera_desc_default */
    int orthographic;   /* 0 perspective, 1 orthographic */
    double position[3], look_at[3], up[3]; /* up need not be orthogonal; not zero */
    double fov;         /* perspective: horizontal angle, degrees, (0, 180) */
    double width;       /* orthographic: image width, metres, > 0 */
} wisp_camera_desc;

typedef struct wisp_light_desc {
    size_t size;        /* sizeof(wisp_light_desc), set by wisp_light_desc_default */
    int point;          /* 0 directional (a sun), 1 point */
    double direction[3]; /* directional: the way the light travels, not zero (normalised) */
    double position[3]; /* point */
    double color[3];    /* >= 0 */
    double fade_distance, fade_power; /* point: POV-Ray fade; distance 0: none; power in (0, 100] */
    double angle;       /* directional: angular diameter, degrees, [0, 180) */
} wisp_light_desc;

typedef struct wisp_optics_desc {
    size_t size;        /* sizeof(wisp_optics_desc), set by wisp_optics_desc_default */
    double absorption[3], scattering[3], emission[3]; /* per unit density, >= 0 */
    double extinction;  /* x in sigma_t = d (A + x S), >= 0 (default 1) */
    size_t phase;       /* index into the phase table (wisp_phase_get_info) */
    double phase_params[4]; /* its parameters, in table order (the first
                             * param_count are read; defaults from the table) */
    int self_shadow;    /* 1 (default): light is attenuated inside the volume */
    int shadow;         /* on solids: 0 by density (default), 1 by bounds, 2 none */
} wisp_optics_desc;

/* The defaults: the placeholder camera above; the default sun; a volume's
 * default optics (absorption 0.05, scattering 1, no emission, extinction
 * 1, isotropic, self-shadowed, shadowing by density). */
WISP_API void wisp_camera_desc_default(wisp_camera_desc *cam);
WISP_API void wisp_light_desc_default(wisp_light_desc *light);
WISP_API void wisp_optics_desc_default(wisp_optics_desc *optics);

WISP_API wisp_status wisp_scene_create(wisp_context *ctx, wisp_scene **out);
WISP_API wisp_status wisp_scene_set_camera(wisp_scene *scene, const wisp_camera_desc *cam);
/* Replaces all lights with count lights (0: darkness but for ambient). */
WISP_API wisp_status wisp_scene_set_lights(wisp_scene *scene, const wisp_light_desc *lights,
                                           size_t count);
/* Appends a volume: the scene takes ownership of volume (committed by now,
 * or committed here) on success only.  name: 1..63 letters, digits, '_',
 * '-', '.' (not first), unique in the scene; NULL gives "volume<i>".
 * optics NULL means the defaults. */
WISP_API wisp_status wisp_scene_add_volume(wisp_scene *scene, const char *name,
                                           wisp_volume *volume, const wisp_optics_desc *optics);
/* A grid volume's emission grid, a scene file's "emission_grid" (fire,
 * docs/models.md "Fire"; the fields are named as its keys): a second,
 * emission-only grid volume that neither absorbs nor scatters nor
 * shadows, and where it reads g >= 0 adds per metre, per channel,
 *   color mode:     color strength g
 *   blackbody mode: tint sigma/pi 1e-6 mix(1, T^4, intensity) bb(T),
 *                   T = temperature g kelvin
 * as Blender's Principled Volume emits (Emission Color and Strength, or
 * Blackbody Intensity, Tint and a Temperature attribute; sigma the
 * Stefan-Boltzmann constant, bb(T) Cycles' blackbody colour of luminance
 * 1).  Only the fields of the mode are read. */
typedef enum wisp_emission_mode {
    WISP_EMISSION_BLACKBODY = 0, /* the grid is a temperature */
    WISP_EMISSION_COLOR = 1      /* the grid scales a colour */
} wisp_emission_mode;

typedef struct wisp_emission_desc {
    size_t size;        /* sizeof(wisp_emission_desc), set by wisp_emission_desc_default */
    int mode;           /* wisp_emission_mode (default blackbody) */
    const char *grid;   /* the grid's name in its .vdb, 1..63 characters, kept for
                         * messages and the POV-Ray export (copied); NULL: "emission" */
    double temperature; /* blackbody: kelvin per unit of the grid, (0, 1e5] (default 1000) */
    double intensity;   /* blackbody: [0, 1] (default 1) */
    double tint[3];     /* blackbody: >= 0 (default 1) */
    double color[3];    /* color: linear, >= 0 (default 1) */
    double strength;    /* color: per unit of the grid, [0, 1e6] (default 1) */
} wisp_emission_desc;

/* Fills emission with the defaults above (Principled Volume's). */
WISP_API void wisp_emission_desc_default(wisp_emission_desc *emission);
/* Gives the volume called name (added by wisp_scene_add_volume; a "grid"
 * model volume) the emission grid grid: a "grid" model volume whose bounds
 * are in that volume's own frame (a scene file maps the second grid's
 * OpenVDB bounds as the volume's "bounds" map its grid's) and that is
 * sampled by its own "interpolate" (a scene file gives it the volume's).
 * It is placed as the volume is: not yet committed, it gets the volume's
 * transform and is committed here; committed, its transform must be the
 * volume's.  The scene takes ownership of grid on success only; an
 * emission grid the volume had is destroyed.  emission NULL means the
 * defaults. */
WISP_API wisp_status wisp_scene_set_volume_emission(wisp_scene *scene, const char *name,
                                                    wisp_volume *grid,
                                                    const wisp_emission_desc *emission);
/* The background colour (the sky dome's below the horizon when there is a
 * sky: it leaves wisp_scene_set_sky's texture as it is) and the ambient
 * light, each channel >= 0. */
WISP_API wisp_status wisp_scene_set_background(wisp_scene *scene, const double color[3],
                                               const double ambient[3]);
/* Image size in pixels (1..65536 each) and samples per pixel (1..65536). */
WISP_API wisp_status wisp_scene_set_image(wisp_scene *scene, size_t width, size_t height, int spp);
/* The integrator (EXACT, POV37 or PATH); the same field as
 * wisp_march_desc.integrator, the last call wins. */
WISP_API wisp_status wisp_scene_set_integrator(wisp_scene *scene, wisp_integrator integrator);

/* The PNG output's exposure (EV, finite, in [-32, 32]) and view (0
 * standard, 1 filmic): a scene file's image.exposure and image.view, what
 * wisp_scene_image_view answers (wisp.h, "View transforms"). */
WISP_API wisp_status wisp_scene_set_view(wisp_scene *scene, double exposure, int view);

/* A scene file's "march" section, every key (docs/scene-format.md gives
 * what each does); the fields are named as the keys. */
typedef struct wisp_march_desc {
    size_t size;                /* sizeof(wisp_march_desc), set by wisp_march_desc_default */
    wisp_integrator integrator; /* EXACT (default), POV37 or PATH */
    int max_bounces;            /* path: scattering events per path, 1..100000 (default 64) */
    uint32_t seed;              /* path: the random streams (default 0) */
    int multiple_scattering_res; /* exact: the multiple-scattering grid's nodes along the
                                  * longest side, 2..128; 0 off (default); -1 on at the
                                  * default resolution (the key's `true`, 40) */
    int multiple_scattering_paths; /* light paths per node, 1..65536 (default 20): the
                                    * grid traces nodes x paths / 8 photons from the
                                    * lights, and paths camera paths per node for
                                    * emission, ambient and solids */
    double noise_target;        /* relative standard error a pixel stops at, [0, 1); 0
                                 * takes every sample (default) */
    double step;                /* view step, metres, > 0; 0 is "auto" (default) */
    double shadow_step;         /* shadow-ray step, metres, > 0; 0 is "auto" (default) */
    int shadows;                /* 0 "rays", 1 "none", 2 "table" (default) */
    int table_res;              /* shadow-table voxels along the longest side, 2..1024 (64) */
    double termination;         /* stop below this transmittance, [0, 1) (default 0.005) */
    int jitter;                 /* 0 or 1: jittered first step (default 1) */
    int skip;                   /* 0 or 1: empty-space skipping (default 1) */
    int cache;                  /* density cache: voxels along the longest side, 1..4096;
                                 * 0 "auto" (default), -1 "off" */
    struct {
        int intervals;          /* 1..1000 (default 1) */
        int samples;            /* 1..10000 (default 10) */
        int aa_level;           /* 0..16 (default 3) */
        double aa_threshold;    /* >= 0 (default 0.1) */
        int multiple_scattering; /* 0 or 1 (default 0) */
    } pov37;                    /* march.pov37: POV-Ray 3.7's media sampling */
} wisp_march_desc;

/* Fills march with the defaults above. */
WISP_API void wisp_march_desc_default(wisp_march_desc *march);
/* Replaces every march setting with march's (NULL: the defaults). */
WISP_API wisp_status wisp_scene_set_march(wisp_scene *scene, const wisp_march_desc *march);

/* A solid of a scene file's "solids" (docs/scene-format.md): its shape and
 * its POV-Ray finish.  Only the fields of its type are read. */
typedef enum wisp_solid_type {
    WISP_SOLID_PLANE = 0,    /* the points p with normal . p = offset */
    WISP_SOLID_SPHERE = 1,   /* center, radius */
    WISP_SOLID_BOX = 2,      /* min, max */
    WISP_SOLID_CYLINDER = 3, /* capped, from base to cap, radius */
    WISP_SOLID_DISC = 4      /* center, normal, radius */
} wisp_solid_type;

typedef struct wisp_solid_desc {
    size_t size;          /* sizeof(wisp_solid_desc), set by wisp_solid_desc_default */
    int type;             /* wisp_solid_type (default plane) */
    double normal[3];     /* plane, disc: not zero, normalised here (default +Z) */
    double offset;        /* plane: metres (default 0) */
    double center[3];     /* sphere, disc (default the origin) */
    double radius;        /* sphere, cylinder, disc: metres, > 0 (default 1) */
    double min[3], max[3]; /* box: min < max on every axis (default -1 and 1) */
    double base[3], cap[3]; /* cylinder: distinct points (default the origin and +Z) */
    /* material */
    int checker;          /* 0: color; 1: a checker of color1 and color2 (figure 2.1) */
    double color[3];      /* >= 0 (default 0.8 grey) */
    double color1[3], color2[3]; /* >= 0 (default 1 and 0.1 grey) */
    double checker_size;  /* metres per square, > 0 (default 1) */
    double ambient, diffuse, phong; /* >= 0 (defaults 0.1, 0.9, 0: POV-Ray's finish) */
    double phong_size;    /* > 0 (default 40) */
} wisp_solid_desc;

/* Fills solid with the defaults above. */
WISP_API void wisp_solid_desc_default(wisp_solid_desc *solid);
/* Appends a solid (a scene has none at first). */
WISP_API wisp_status wisp_scene_add_solid(wisp_scene *scene, const wisp_solid_desc *solid);

/* The background's sky dome (background.sky): Gardner's texture on it
 * (wisp_gardner_desc: seed, terms 1..16, frequency > 0 up to 1e6, coverage
 * and sharpness in [0, 1], sky and cloud colours >= 0, form 0 periodic or 1
 * peachey), with wisp_scene_set_background's colour below the horizon.
 * NULL: no sky, the plain colour again. */
WISP_API wisp_status wisp_scene_set_sky(wisp_scene *scene, const wisp_gardner_desc *sky);
/* The dome texture's scale (background.sky.scale, > 0, default 1). */
WISP_API wisp_status wisp_scene_set_sky_scale(wisp_scene *scene, double scale);
/* Whether the background lights the volumes as Blender's world does (a
 * scene file's sky_light, default 0: the path integrator meets it exactly,
 * exact takes it as 16 shadowed directional lights over the sphere, pov37
 * and the POV-Ray export ignore it).  on is 0 or 1. */
WISP_API wisp_status wisp_scene_set_sky_light(wisp_scene *scene, int on);

WISP_API wisp_status wisp_scene_commit(wisp_scene *scene);

/* ------------------------------------------------------------------------ */
/* Rendering (layers 5-6) and images                                         */
/* ------------------------------------------------------------------------ */

typedef struct wisp_image wisp_image;


/* Overrides of the scene's settings; 0 / WISP_INTEGRATOR_SCENE keep them.
 * width, height: pixels (0..65536); spp: samples per pixel (0..65536; 1 puts
 * each pixel's ray through its centre, as POV-Ray; more are stratified and
 * box-filtered).  docs/rendering.md describes both integrators. */
typedef struct wisp_render_options {
    size_t size; /* sizeof(wisp_render_options), set by wisp_render_options_default */
    size_t width, height;
    int spp;
    wisp_integrator integrator;
    double time; /* wisp time in seconds passed to every density (default 0) */
} wisp_render_options;

/* Fills opt with "keep the scene's settings": size, image sizes 0,
 * integrator WISP_INTEGRATOR_SCENE, time 0. */
WISP_API void wisp_render_options_default(wisp_render_options *opt);
/* Renders with the context's threads; the image is the same for any thread
 * count.  *out is a linear RGB float image to destroy with wisp_image_destroy.
 * opt may be NULL (the scene's settings).  progress is called from the
 * calling thread only (after each finished 16x16 tile it rendered, with the
 * fraction of tiles done); returning false stops the render within about a
 * tile's time: WISP_STATUS_CANCELLED, *out NULL.  Other failures:
 * WISP_STATUS_INVALID_ARGUMENT (bad overrides, degenerate camera),
 * WISP_STATUS_OUT_OF_MEMORY (image above wisp's allocation limit).  The
 * scene may be rendered by several threads at once (each call its own
 * image). */
WISP_API wisp_status wisp_render(const wisp_scene *scene, const wisp_render_options *opt,
                                 wisp_progress_fn progress, void *user, wisp_image **out);

/* A black width x height image (both >= 1 and at most INT_MAX, else
 * WISP_STATUS_INVALID_ARGUMENT; WISP_STATUS_OUT_OF_MEMORY when
 * 12 * width * height bytes overflow or exceed the allocation limit). */
WISP_API wisp_status wisp_image_create(wisp_context *ctx, size_t width, size_t height,
                                       wisp_image **out);
WISP_API void wisp_image_destroy(wisp_image *image);
WISP_API size_t wisp_image_width(const wisp_image *image);
WISP_API size_t wisp_image_height(const wisp_image *image);
/* Linear RGB, 3 floats per pixel, rows top to bottom; owned by the image. */
WISP_API float *wisp_image_pixels(wisp_image *image);
WISP_API const float *wisp_image_pixels_const(const wisp_image *image);
/* PNG of 8 or 16 bits, RGB; sRGB-encoded (with an sRGB chunk) unless linear
 * (gAMA 1.0).  Each channel is clipped to [0, 1] and quantised as POV-Ray
 * does, floor(x * (2^bits - 1) + 0.5).  Written atomically (temp + rename). */
WISP_API wisp_status wisp_image_write_png(const wisp_image *image, const char *path, int bits,
                                          bool linear);
/* PFM (linear float, little-endian).  Written atomically. */
WISP_API wisp_status wisp_image_write_pfm(const wisp_image *image, const char *path);
/* Reads a PNG (8 or 16 bit grey, grey+alpha, RGB, RGBA or palette; alpha is
 * dropped) as code / (2^bits - 1), sRGB-decoded if srgb.  WISP_STATUS_IO if
 * it cannot be opened, WISP_STATUS_PARSE if it is not a valid PNG. */
WISP_API wisp_status wisp_image_read_png(wisp_context *ctx, const char *path, bool srgb,
                                         wisp_image **out);
/* Reads a PFM ("PF" colour or "Pf" grey, either
 * byte order) into a linear RGB image, rows top to bottom. */
WISP_API wisp_status wisp_image_read_pfm(wisp_context *ctx, const char *path, wisp_image **out);

/* OpenEXR, the HDR format Blender and compositors read: one scanline part,
 * channels R, G, B of the linear image as it is (no exposure, no view; values
 * above 1 kept), ZIP compressed (lossless), data and display window
 * (0, 0) - (width - 1, height - 1), line order increasing Y, Rec. 709
 * chromaticities (wisp's linear RGB).  bits 16 writes half floats (rounded to
 * nearest: relative error at most 2^-11 for |x| in [6.1e-5, 65504]; larger
 * values become +inf), bits 32 floats (exact).  Written atomically.
 * WISP_STATUS_INVALID_ARGUMENT for other bits, WISP_STATUS_IO if the file
 * cannot be made or written. */
WISP_API wisp_status wisp_image_write_exr(const wisp_image *image, const char *path, int bits);
/* Reads the R, G, B channels (half, float or uint; a missing one reads as 0,
 * a file with none of them but Y reads Y as grey) of a scanline OpenEXR's
 * first part into a linear image the size of its data window, rows top to
 * bottom.  WISP_STATUS_IO if it cannot be opened, WISP_STATUS_PARSE if it
 * is not a readable scanline OpenEXR (tiled, deep and subsampled files are
 * refused). */
WISP_API wisp_status wisp_image_read_exr(wisp_context *ctx, const char *path, wisp_image **out);

/* View transforms: how a scene-linear value x becomes a display value in
 * [0, 1] for an 8- or 16-bit PNG, after the exposure: x * 2^exposure.
 * - STANDARD: the sRGB transfer curve (IEC 61966-2-1) on x clipped to
 *   [0, 1]; what wisp_image_write_png writes when linear is false.
 * - FILMIC: a log encoding of 16.5 stops around 0.18 (10 below, 6.5 above)
 *   followed by a contrast sigmoid: 0 -> 0, 0.18 -> 0.5, highlights roll
 *   off smoothly into 1 at 0.18 * 2^6.5 = 16.29, with zero slope there
 *   (docs/rendering.md gives the formula).  wisp's own curve, in the spirit
 *   of Blender's Filmic, not Blender's LUT.
 * - LINEAR: x clipped to [0, 1], no curve (linear is true in
 *   wisp_image_write_png).
 * Each channel is mapped on its own. */
typedef enum wisp_view {
    WISP_VIEW_STANDARD = 0,
    WISP_VIEW_FILMIC = 1,
    WISP_VIEW_LINEAR = 2
} wisp_view;

/* The display value in [0, 1] of one scene-linear value (NaN -> 0): the
 * curve the PNG writer quantises.  exposure in EV, finite, in [-32, 32] (as
 * Blender's); other values and unknown views give 0. */
WISP_API float wisp_view_apply(wisp_view view, double exposure, float linear);
/* wisp_image_write_png with an exposure (EV in [-32, 32], finite) and a view:
 * each channel is wisp_view_apply(view, exposure, x), quantised as
 * wisp_image_write_png does, floor(v * (2^bits - 1) + 0.5); the PNG has an
 * sRGB chunk for STANDARD and FILMIC, gAMA 1.0 for LINEAR.  At exposure 0
 * STANDARD and LINEAR write the same bytes as wisp_image_write_png with
 * linear false and true.  WISP_STATUS_INVALID_ARGUMENT for a bad bits,
 * exposure or view. */
WISP_API wisp_status wisp_image_write_png_view(const wisp_image *image, const char *path, int bits,
                                               double exposure, wisp_view view);
/* The exposure and view a scene's "image" asks for PNG output (0 and
 * WISP_VIEW_STANDARD by default; 0 and STANDARD for NULL).  The render
 * itself is linear and does not use them; wisp render passes them to
 * wisp_image_write_png_view. */
WISP_API void wisp_scene_image_view(const wisp_scene *scene, double *exposure, wisp_view *view);

/* What a render did, for summaries and benchmarks.
 * Counts are totals over all threads and samples (identical for any thread
 * count); seconds is wall-clock time of the render call. */
typedef struct wisp_render_stats {
    size_t size;              /* the caller sets sizeof(wisp_render_stats) */
    uint64_t camera_rays;     /* primary rays: width * height * spp, fewer with march.noise_target */
    uint64_t shadow_rays;     /* rays towards lights (from volume samples and solids) */
    uint64_t density_samples; /* density evaluations, view and shadow rays together */
    double seconds;
} wisp_render_stats;

/* wisp_render, also filling *stats (may be NULL; else stats->size set by
 * the caller, the rest is written).  Same contract otherwise. */
WISP_API wisp_status wisp_render_with_stats(const wisp_scene *scene, const wisp_render_options *opt,
                                            wisp_progress_fn progress, void *user, wisp_image **out,
                                            wisp_render_stats *stats);
/* wisp_render_with_stats for rows [row0, row1) of the image only (row1
 * above the height means the height): those rows are bit for bit the
 * whole render's (a pixel depends on its indices alone), the others black.
 * A tile of a split render (docs/scale-out.md) is such a band.
 * INVALID_ARGUMENT unless row0 < min(row1, height). */
WISP_API wisp_status wisp_render_rows(const wisp_scene *scene, const wisp_render_options *opt,
                                      size_t row0, size_t row1, wisp_progress_fn progress,
                                      void *user, wisp_image **out, wisp_render_stats *stats);

/* ------------------------------------------------------------------------ */
/* POV-Ray export (layer 7)                                                  */
/* ------------------------------------------------------------------------ */

typedef struct wisp_pov_options {
    size_t size;  /* sizeof(wisp_pov_options), set by wisp_pov_options_default */
    int res;      /* voxels along the longest side of each volume's bounds (default 64) */
    int bits;     /* df3 bits: 8, 16 or 32 (default 16) */
    double time;  /* wisp time (default 0) */
    int frame;    /* -1: no frame number in names; otherwise appended as _NNNN */
    size_t width, height; /* pixels, 0..65536; 0 = the scene's image size (one of them 0:
                           * that side follows the scene's aspect ratio) */
} wisp_pov_options;

/* Fills opt with the defaults: size, res 64, bits 16, time 0, frame -1, width and
 * height 0 (the scene's). */
WISP_API void wisp_pov_options_default(wisp_pov_options *opt);
/* Writes path (.pov) and one df3 per volume beside it, named
 * <pov stem>_<volume name>[_<frame>].df3, plus <pov stem>_sky[_<frame>].png
 * when the background is a sky, plus <pov stem>_<volume name>_ms[_r|_g|_b]
 * [_<frame>].df3 per scattering volume when the scene's
 * march.pov37.multiple_scattering is on (the multiple-scattering grid as
 * emitting media, docs/povray.md).  Each file written atomically; the df3s and
 * the sky are staged and renamed into place before the .pov is committed, so
 * a failure or a cancel (progress returning false) leaves none of them.
 *
 * The .pov is POV-Ray 3.7 (#version 3.7, assumed_gamma 1.0), self-contained,
 * in POV-Ray's axes: wisp (x, y, z) is written <x, z, y>, which keeps the
 * picture un-mirrored.  Each volume is a hollow box with pigment {rgbt 1}
 * and media whose coefficients are the volume's optics times the df3's
 * scale (the density the largest integer stands for: the grid's maximum,
 * so density stays absolute); the scene ambient's in-scattering is added to
 * the emission; sampling comes from the scene's march.pov37 settings.  Baked
 * volumes are padded by 2 zero voxels and shifted half a voxel so that
 * POV-Ray's interpolate 1 samples land on the bake's voxel centres; grid
 * volumes read as a df3 is read are written on their own samples over their
 * bounds, and grid volumes read as OpenVDB reads a grid (a .vdb) on their
 * own samples plus one background voxel per side, shifted as a bake is.
 * The df3s keep wisp's axis order (they read back unchanged); the .pov
 * swaps their y and z.
 * docs/povray.md documents the mapping.  opt may be NULL (the defaults);
 * progress covers the bakes.  Thread-safe for distinct scenes. */
WISP_API wisp_status wisp_export_pov(const wisp_scene *scene, const char *path,
                                     const wisp_pov_options *opt, wisp_progress_fn progress,
                                     void *user);

#ifdef __cplusplus
}
#endif

#endif /* WISP_WISP_H */

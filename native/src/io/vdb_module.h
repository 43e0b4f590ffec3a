/* vdb_module.h: the boundary between libwisp and its OpenVDB module.
 *
 * OpenVDB is the only C++ dependency, and loading it costs every process
 * that links it: libopenvdb, TBB, Boost.Iostreams, log4cplus, blosc and
 * their C++ relocations took 83 ms of the 86 ms a `wisp --version` spent
 * (perf stat, this machine), a quarter of a whole default render.  So the
 * .vdb reader and writer live in a separate module, libwisp_vdb.so
 * (io_vdb.cpp), that vdb_loader.c opens with dlopen the first time a .vdb is
 * touched, and a library or add-on without libopenvdb on the system still
 * loads and says plainly why .vdb files are unavailable.
 *
 * The module does not link libwisp: everything it needs from the library
 * comes through the host table below, so a process holding the static
 * library (the tests) and the module never mixes two copies of wisp's
 * state.  Both sides are built from one tree, so they share grid.h and
 * atomic_file.h; VDB_MODULE_ABI guards against a stale module. */
#ifndef WISP_VDB_MODULE_H
#define WISP_VDB_MODULE_H

#include "atomic_file.h"
#include "grid.h"
#include "wisp/wisp.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VDB_MODULE_ABI 3
#define VDB_MODULE_NAME "libwisp_vdb.so"
#define VDB_MODULE_ENTRY "wisp_vdb_module"

typedef struct vdb_host {
    wisp_status (*fail)(wisp_context *ctx, wisp_status status, const char *fmt, ...);
    wisp_status (*grid_alloc)(wisp_context *ctx, size_t nx, size_t ny, size_t nz,
                              const char *what, wisp_grid **out);
    void (*grid_destroy)(wisp_grid *grid);
    wisp_status (*file_open)(wisp_context *ctx, atomic_file *f, const char *path);
    wisp_status (*file_commit)(wisp_context *ctx, atomic_file *f);
    void (*file_abort)(atomic_file *f);
} vdb_host;

typedef struct vdb_module {
    int abi; /* VDB_MODULE_ABI */
    /* wisp_grid_write_vdb, wisp_grid_read_vdb_grid and wisp_vdb_list_grids
     * (wisp.h), arguments already checked for NULL by the loader (opt may
     * be NULL: "density") */
    wisp_status (*write)(const vdb_host *host, const wisp_grid *grid, const char *path);
    wisp_status (*read)(const vdb_host *host, wisp_context *ctx, const char *path,
                        const wisp_vdb_read_options *opt, wisp_grid **out);
    wisp_status (*list)(const vdb_host *host, wisp_context *ctx, const char *path,
                        wisp_vdb_grid_info *out, size_t cap, size_t *count);
    /* A grid_sampler_fn (grid.h) by OpenVDB's own samplers:
     * tools::BoxSampler (trilinear over the 8 surrounding voxels) or, with
     * nearest, tools::PointSampler (the voxel whose centre is nearest). */
    grid_sampler_fn sample;
} vdb_module;

/* The loaded module, or NULL when OpenVDB is unavailable (vdb_loader.c;
 * libwisp only, the module itself never calls it). */
const vdb_module *vdb_module_get(void);

/* What wisp.h's wisp_has_openvdb, wisp_grid_write_vdb,
 * wisp_grid_read_vdb_grid and wisp_vdb_list_grids do, with their contracts
 * (vdb_loader.c; opt NULL reads "density"). */
bool vdb_available(void);
wisp_status vdb_grid_write(const wisp_grid *grid, const char *path);
wisp_status vdb_grid_read(wisp_context *ctx, const char *path, const wisp_vdb_read_options *opt,
                          wisp_grid **out);
wisp_status vdb_grid_list(wisp_context *ctx, const char *path, wisp_vdb_grid_info *out,
                          size_t cap, size_t *count);

/* The module's one exported symbol (VDB_MODULE_ENTRY). */
typedef const vdb_module *(*vdb_module_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif

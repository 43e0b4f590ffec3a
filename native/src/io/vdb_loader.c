/* vdb_loader.c: what wisp_has_openvdb, wisp_grid_write_vdb,
 * wisp_grid_read_vdb[_grid] and wisp_vdb_list_grids do (vdb_available,
 * vdb_grid_write, vdb_grid_read, vdb_grid_list), through the OpenVDB module
 * (vdb_module.h), opened once, on first use.
 *
 * Where the module is looked for, in order: $WISP_VDB_MODULE (a path); the
 * folder of the libwisp that holds this code (dladdr: the installed or
 * build-tree libwisp.so and the module sit side by side); the module's
 * build-tree path (WISP_VDB_MODULE_BUILD_PATH, for programs linking the
 * static library in the build tree, such as the tests); the dynamic
 * linker's own search (LD_LIBRARY_PATH, the cache).  A build without
 * OpenVDB defines no WISP_VDB_MODULE_BUILD_PATH and says so. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "context.h"
#include "grid.h"
#include "struct_size.h"
#include "vdb_module.h"

static const vdb_host host = {
    .fail = wisp_fail,
    .grid_alloc = grid_alloc,
    .grid_destroy = grid_destroy,
    .file_open = atomic_file_open,
    .file_commit = atomic_file_commit,
    .file_abort = atomic_file_abort,
};

/* Written once under pthread_once, then only read. */
static pthread_once_t load_once = PTHREAD_ONCE_INIT;
static const vdb_module *module;
static char why[512];

static const vdb_module *try_open(const char *path, char *err, size_t errlen)
{
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(err, errlen, "%s", e ? e : path);
        return NULL;
    }
    vdb_module_entry_fn entry;
    *(void **)&entry = dlsym(h, VDB_MODULE_ENTRY); /* POSIX's sanctioned cast */
    const vdb_module *m = entry ? entry() : NULL;
    if (!m || m->abi != VDB_MODULE_ABI || !m->write || !m->read || !m->list || !m->sample) {
        snprintf(err, errlen, "%s: not a wisp OpenVDB module of this version", path);
        dlclose(h);
        return NULL;
    }
    return m; /* never closed: OpenVDB's registry lives as long as the process */
}

static void load(void)
{
    char err[256] = "";
    const char *env = getenv("WISP_VDB_MODULE");
    if (env && *env) {
        module = try_open(env, err, sizeof err);
        if (!module)
            snprintf(why, sizeof why, "WISP_VDB_MODULE=%s: %s", env, err);
        return; /* an explicit choice is not second-guessed */
    }
    Dl_info info;
    if (dladdr((void *)&load_once, &info) && info.dli_fname) {
        const char *slash = strrchr(info.dli_fname, '/');
        if (slash) {
            char path[4096];
            int n = snprintf(path, sizeof path, "%.*s/%s", (int)(slash - info.dli_fname),
                             info.dli_fname, VDB_MODULE_NAME);
            if (n > 0 && (size_t)n < sizeof path && (module = try_open(path, err, sizeof err)))
                return;
        }
    }
#ifdef WISP_VDB_MODULE_BUILD_PATH
    if ((module = try_open(WISP_VDB_MODULE_BUILD_PATH, err, sizeof err)))
        return;
#endif
    if ((module = try_open(VDB_MODULE_NAME, err, sizeof err)))
        return;
#ifdef WISP_VDB_MODULE_BUILD_PATH
    snprintf(why, sizeof why,
             "the OpenVDB module %s could not be loaded (%s); is libopenvdb installed "
             "(Debian: libopenvdb10.0)?", VDB_MODULE_NAME, err);
#else
    snprintf(why, sizeof why,
             "this wisp was built without OpenVDB (install libopenvdb-dev and libboost-dev and "
             "rebuild with -DWISP_WITH_OPENVDB=ON to use .vdb files)");
#endif
}

static const vdb_module *get(void)
{
    pthread_once(&load_once, load);
    return module;
}

const vdb_module *vdb_module_get(void) { return get(); }

bool vdb_available(void) { return get() != NULL; }

wisp_status vdb_grid_write(const wisp_grid *grid, const char *path)
{
    if (!grid)
        return WISP_STATUS_INVALID_ARGUMENT;
    const vdb_module *m = get();
    if (!m)
        return wisp_fail(grid->ctx, WISP_STATUS_UNSUPPORTED, "%s: cannot write .vdb: %s",
                         path ? path : "(null)", why);
    return m->write(&host, grid, path);
}

wisp_status vdb_grid_read(wisp_context *ctx, const char *path, const wisp_vdb_read_options *opt,
                          wisp_grid **out)
{
    if (out)
        *out = NULL;
    const vdb_module *m = get();
    if (!m)
        return wisp_fail(ctx, WISP_STATUS_UNSUPPORTED, "%s: cannot read .vdb: %s",
                         path ? path : "(null)", why);
    wisp_vdb_read_options o = {sizeof o, NULL, 0};
    wisp_status st;
    if (opt && (st = struct_size_read(ctx, "wisp_vdb_read_options", &o, sizeof o, opt, sizeof o)))
        return st;
    return m->read(&host, ctx, path, &o, out);
}

wisp_status vdb_grid_list(wisp_context *ctx, const char *path, wisp_vdb_grid_info *out,
                          size_t cap, size_t *count)
{
    if (!count || (cap && !out))
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_vdb_list_grids: count is NULL, or out is NULL with cap > 0");
    *count = 0;
    const vdb_module *m = get();
    if (!m)
        return wisp_fail(ctx, WISP_STATUS_UNSUPPORTED, "%s: cannot read .vdb: %s",
                         path ? path : "(null)", why);
    return m->list(&host, ctx, path, out, cap, count);
}

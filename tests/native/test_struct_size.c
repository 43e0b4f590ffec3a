/* test_struct_size.c: the leading size field of the public options and
 * stats structs (wisp.h, "Conventions").  A struct filled by its
 * _default() function (or with size = sizeof) is read; size 0, a size
 * below the first version's and one above this library's are each refused
 * with INVALID_ARGUMENT and a message naming the struct, and nothing is
 * rendered, written or added; the records the library fills (parameter
 * rows, .vdb grid records) are refused the same way and left unwritten.
 * Image sizes in the options are size_t, refused above 65536.  (This is the first version with the field,
 * so no smaller older size exists yet to test.) */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include <wisp/wisp.h>

static const char *scene_text =
    "{\"camera\": {\"position\": [0, -4, 0], \"look_at\": [0, 0, 0]},"
    " \"image\": {\"width\": 4, \"height\": 4},"
    " \"volumes\": [{\"model\": \"uniform\"}]}";

static int mentions(wisp_context *ctx, const char *what)
{
    return strstr(wisp_context_last_error(ctx), what) != NULL;
}

int main(void)
{
    wisp_context *ctx = NULL;
    wisp_scene *scene = NULL;
    CHECK(wisp_context_create(&ctx) == WISP_STATUS_OK);
    CHECK_OK(ctx, wisp_scene_parse(ctx, scene_text, NULL, "size.json", &scene));
    if (!scene)
        return check_summary();

    /* render options */
    wisp_render_options o;
    wisp_render_options_default(&o);
    CHECK(o.size == sizeof o);
    wisp_image *im = NULL;
    CHECK_OK(ctx, wisp_render(scene, &o, NULL, NULL, &im));
    CHECK(im != NULL && wisp_image_width(im) == 4);
    wisp_image_destroy(im);
    size_t bad[3] = {0, sizeof(size_t), sizeof o + 8};
    for (int i = 0; i < 3; i++) {
        o.size = bad[i];
        im = NULL;
        CHECK(wisp_render(scene, &o, NULL, NULL, &im) == WISP_STATUS_INVALID_ARGUMENT);
        CHECK(im == NULL);
        CHECK(mentions(ctx, "wisp_render_options: size"));
    }
    CHECK(mentions(ctx, "set it to sizeof(wisp_render_options)"));

    /* render stats: refused before rendering; a good size gets the counts */
    wisp_render_stats st;
    memset(&st, 0xab, sizeof st);
    st.size = 0;
    im = NULL;
    CHECK(wisp_render_with_stats(scene, NULL, NULL, NULL, &im, &st) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(im == NULL && mentions(ctx, "wisp_render_stats: size 0"));
    st.size = sizeof st;
    CHECK_OK(ctx, wisp_render_with_stats(scene, NULL, NULL, NULL, &im, &st));
    CHECK(st.size == sizeof st);
    CHECK(st.camera_rays == 16); /* 4 x 4 pixels, 1 sample */
    wisp_image_destroy(im);

    /* pov options: a refused export leaves no file */
    char dir[] = "/tmp/wisp_struct_size_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char pov[256];
    snprintf(pov, sizeof pov, "%s/s.pov", dir);
    wisp_pov_options po;
    wisp_pov_options_default(&po);
    CHECK(po.size == sizeof po);
    po.size = 0;
    CHECK(wisp_export_pov(scene, pov, &po, NULL, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(mentions(ctx, "wisp_pov_options: size 0"));
    CHECK(access(pov, F_OK) != 0);

    /* primitive */
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, "cloud", &v));
    wisp_primitive p;
    memset(&p, 0, sizeof p);
    p.type = WISP_PRIM_SPHERE;
    p.radius = 0.5;
    CHECK(wisp_volume_add_primitive(v, &p) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(mentions(ctx, "wisp_primitive: size 0"));
    CHECK(wisp_volume_primitive_count(v) == 0);
    p.size = sizeof p;
    CHECK_OK(ctx, wisp_volume_add_primitive(v, &p));
    CHECK(wisp_volume_primitive_count(v) == 1);
    wisp_volume_destroy(v);

    /* noise desc and df3 options */
    wisp_noise_desc nd;
    wisp_noise_desc_default(&nd);
    CHECK(nd.size == sizeof nd);
    nd.size = 0;
    wisp_noise *noise = NULL;
    CHECK(wisp_noise_create(ctx, &nd, &noise) == WISP_STATUS_INVALID_ARGUMENT && noise == NULL);
    CHECK(mentions(ctx, "wisp_noise_desc: size 0"));
    nd.size = sizeof nd;
    CHECK_OK(ctx, wisp_noise_create(ctx, &nd, &noise));
    wisp_noise_destroy(noise);
    wisp_grid *g = NULL;
    CHECK_OK(ctx, wisp_grid_create(ctx, 2, 2, 2, &g));
    wisp_df3_options d3;
    wisp_df3_options_default(&d3);
    CHECK(d3.size == sizeof d3);
    d3.size = sizeof d3 + 1;
    char df3[256];
    snprintf(df3, sizeof df3, "%s/g.df3", dir);
    CHECK(wisp_grid_write_df3(g, df3, &d3) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(mentions(ctx, "wisp_df3_options: size"));
    CHECK(access(df3, F_OK) != 0);
    d3.size = sizeof d3;
    CHECK_OK(ctx, wisp_grid_write_df3(g, df3, &d3));
    CHECK(access(df3, F_OK) == 0);
    unlink(df3);
    wisp_grid_destroy(g);

    /* size_t image sizes: 65536 pixels a side at most, in both options */
    wisp_render_options_default(&o);
    o.width = 65537;
    im = NULL;
    CHECK(wisp_render(scene, &o, NULL, NULL, &im) == WISP_STATUS_INVALID_ARGUMENT && im == NULL);
    CHECK(mentions(ctx, "got 65537 x 0"));
    wisp_pov_options_default(&po);
    po.height = 65537;
    CHECK(wisp_export_pov(scene, pov, &po, NULL, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(mentions(ctx, "image size 0x65537 is outside 0..65536"));
    CHECK(access(pov, F_OK) != 0);

    /* a band of rows (size_t indices): those rows are the whole render's,
     * the others black; an empty band is refused */
    {
        wisp_image *whole = NULL, *band = NULL;
        CHECK_OK(ctx, wisp_render(scene, NULL, NULL, NULL, &whole));
        CHECK_OK(ctx, wisp_render_rows(scene, NULL, 2, 99, NULL, NULL, &band, NULL));
        if (whole && band) {
            const float *a = wisp_image_pixels_const(whole), *b = wisp_image_pixels_const(band);
            CHECK(memcmp(a + 2 * 4 * 3, b + 2 * 4 * 3, 2 * 4 * 3 * sizeof(float)) == 0);
            int black = 1;
            for (size_t i = 0; i < 2 * 4 * 3; i++)
                black &= b[i] == 0.0f;
            CHECK(black);
            float lit = 0.0f; /* the whole render's first rows are not black */
            for (size_t i = 0; i < 2 * 4 * 3; i++)
                lit = a[i] > lit ? a[i] : lit;
            CHECK(lit > 0.0f);
        }
        wisp_image_destroy(whole);
        wisp_image_destroy(band);
        band = NULL;
        CHECK(wisp_render_rows(scene, NULL, 4, 9, NULL, NULL, &band, NULL) ==
                  WISP_STATUS_INVALID_ARGUMENT &&
              band == NULL);
        CHECK(mentions(ctx, "rows 4..4 are not a band of a 4-row image"));
    }

    /* parameter rows: a bad size writes nothing; a good one gets the row
     * (the uniform model's first row is its density, default 1) and keeps
     * the caller's size */
    size_t bad_rows[2] = {0, sizeof(wisp_param_info) + 8};
    for (int i = 0; i < 2; i++) {
        wisp_param_info pi;
        memset(&pi, 0, sizeof pi);
        pi.size = bad_rows[i];
        CHECK(wisp_model_param_info("uniform", 0, &pi) == WISP_STATUS_INVALID_ARGUMENT);
        CHECK(pi.name == NULL && pi.size == bad_rows[i]);
    }
    wisp_param_info pi = {.size = sizeof pi};
    CHECK(wisp_model_param_info("uniform", 0, &pi) == WISP_STATUS_OK);
    CHECK(pi.size == sizeof pi && pi.name && !strcmp(pi.name, "density"));
    CHECK(pi.default_value == 1.0 && pi.type == WISP_PARAM_FLOAT);
    /* the first phase with a parameter: its row, and size 0 refused */
    for (size_t k = 0; k < wisp_phase_count(); k++) {
        wisp_phase_info ph = {.size = sizeof ph};
        CHECK(wisp_phase_get_info(k, &ph) == WISP_STATUS_OK);
        if (ph.param_count == 0)
            continue;
        wisp_param_info pp;
        memset(&pp, 0, sizeof pp);
        CHECK(wisp_phase_param_info(k, 0, &pp) == WISP_STATUS_INVALID_ARGUMENT && !pp.name);
        pp.size = sizeof pp;
        CHECK(wisp_phase_param_info(k, 0, &pp) == WISP_STATUS_OK && pp.name && pp.size == sizeof pp);
        break;
    }

    /* brick records, written and read back: a bad size touches no file */
    {
        char brick[256];
        snprintf(brick, sizeof brick, "%s/b.brick", dir);
        float slab[4] = {1, 2, 3, 4};
        wisp_brick_info b;
        memset(&b, 0, sizeof b);
        b.source = 42, b.index = 1, b.count = 1;
        b.dims[0] = 2, b.dims[1] = 2, b.dims[2] = 1;
        b.z0 = 0, b.z1 = 1;
        b.max[0] = b.max[1] = b.max[2] = 1.0;
        snprintf(b.volume, sizeof b.volume, "v");
        snprintf(b.model, sizeof b.model, "uniform");
        CHECK(wisp_brick_write(ctx, brick, &b, slab) == WISP_STATUS_INVALID_ARGUMENT);
        CHECK(mentions(ctx, "wisp_brick_info: size 0") && access(brick, F_OK) != 0);
        b.size = sizeof b;
        CHECK_OK(ctx, wisp_brick_write(ctx, brick, &b, slab));
        wisp_brick_info r;
        memset(&r, 0, sizeof r);
        wisp_grid *rs = NULL;
        CHECK(wisp_brick_read(ctx, brick, &r, &rs) == WISP_STATUS_INVALID_ARGUMENT && rs == NULL);
        CHECK(mentions(ctx, "wisp_brick_info: size 0") && r.source == 0);
        r.size = sizeof r;
        CHECK_OK(ctx, wisp_brick_read(ctx, brick, &r, &rs));
        CHECK(r.size == sizeof r && r.source == 42 && r.dims[0] == 2 && !strcmp(r.model, "uniform"));
        CHECK(rs && wisp_grid_data(rs)[3] == 4.0f);
        wisp_grid_destroy(rs);
        const char *paths[1] = {brick};
        wisp_brick_info m;
        memset(&m, 0, sizeof m);
        m.size = sizeof m + 8;
        rs = NULL;
        CHECK(wisp_brick_merge(ctx, paths, 1, &m, &rs) == WISP_STATUS_INVALID_ARGUMENT && !rs);
        m.size = sizeof m;
        CHECK_OK(ctx, wisp_brick_merge(ctx, paths, 1, &m, &rs));
        CHECK(m.source == 42 && m.size == sizeof m);
        wisp_grid_destroy(rs);
        unlink(brick);
    }

    /* cloud type records */
    wisp_cloud_type_info ct;
    memset(&ct, 0, sizeof ct);
    CHECK(wisp_cloud_type_get_info(0, &ct) == WISP_STATUS_INVALID_ARGUMENT && ct.name == NULL);
    ct.size = sizeof ct;
    CHECK(wisp_cloud_type_get_info(0, &ct) == WISP_STATUS_OK && ct.size == sizeof ct);
    CHECK(ct.name && !strcmp(ct.name, "cumulus_humilis") && ct.billow == 0.6);

    /* .vdb grid records: out[0].size is the records' size */
    if (wisp_has_openvdb()) {
        char vdb[256];
        snprintf(vdb, sizeof vdb, "%s/g.vdb", dir);
        wisp_grid *vg = NULL;
        CHECK_OK(ctx, wisp_grid_create(ctx, 2, 2, 2, &vg));
        wisp_grid_data(vg)[3] = 1.0f;
        CHECK_OK(ctx, wisp_grid_write_vdb(vg, vdb));
        wisp_grid_destroy(vg);
        wisp_vdb_grid_info gi[2];
        memset(gi, 0, sizeof gi);
        size_t count = 99;
        CHECK(wisp_vdb_list_grids(ctx, vdb, gi, 2, &count) == WISP_STATUS_INVALID_ARGUMENT);
        CHECK(mentions(ctx, "wisp_vdb_grid_info: size 0") && gi[0].name[0] == 0);
        gi[0].size = sizeof gi[0];
        CHECK_OK(ctx, wisp_vdb_list_grids(ctx, vdb, gi, 2, &count));
        CHECK(count == 1 && gi[0].size == sizeof gi[0] && !strcmp(gi[0].name, "density"));
        CHECK(gi[0].active_voxels == 1);
        /* cap 0 needs no record */
        CHECK_OK(ctx, wisp_vdb_list_grids(ctx, vdb, NULL, 0, &count));
        CHECK(count == 1);
        unlink(vdb);
    }

    rmdir(dir);
    wisp_scene_destroy(scene);
    wisp_context_destroy(ctx);
    return check_summary();
}

/* camera.c: perspective (horizontal fov) and orthographic cameras with
 * POV-Ray's pixel centres, and the stratified supersampling pattern. */
#include "camera.h"

#include <math.h>
#include <stdint.h>

int camera_setup(camera_rig *rig, const scene_camera *cam, int width, int height)
{
    vec3 f = v3_sub(cam->look_at, cam->position);
    float fl = v3_len(f);
    if (!(fl > 0.0f) || width <= 0 || height <= 0)
        return 0;
    f = v3_scale(f, 1.0f / fl);
    vec3 r = v3_cross(f, cam->up);
    float rl = v3_len(r);
    if (!(rl > 1e-6f * v3_len(cam->up)) || !(rl > 0.0f))
        return 0;
    r = v3_scale(r, 1.0f / rl);
    rig->type = cam->type;
    rig->position = cam->position;
    rig->forward = f;
    rig->right = r;
    rig->up = v3_cross(r, f);
    float aspect = (float)height / (float)width;
    if (cam->type == CAMERA_ORTHOGRAPHIC) {
        if (!(cam->width > 0.0f) || !isfinite(cam->width))
            return 0;
        rig->sx = cam->width;
    } else {
        if (!(cam->fov > 0.0f && cam->fov < 180.0f))
            return 0;
        /* POV-Ray: the right vector spans the image; with the direction of
         * unit length its length is 2 tan(angle / 2). */
        rig->sx = 2.0f * (float)tan((double)cam->fov * 3.14159265358979323846 / 360.0);
    }
    rig->sy = rig->sx * aspect;
    return 1;
}

void camera_ray(const camera_rig *rig, float x, float y, vec3 *origin, vec3 *dir)
{
    vec3 offset = v3_add(v3_scale(rig->right, x * rig->sx), v3_scale(rig->up, y * rig->sy));
    if (rig->type == CAMERA_ORTHOGRAPHIC) {
        *origin = v3_add(rig->position, offset);
        *dir = rig->forward;
    } else {
        *origin = rig->position;
        *dir = v3_norm(v3_add(rig->forward, offset));
    }
}

uint32_t camera_hash(uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
    /* Chained integer finaliser (C. Wellons' lowbias32): well mixed, cheap,
     * and the same on every machine. */
    uint32_t h = 0x9e3779b9u;
    uint32_t in[4] = {a, b, c, d};
    for (int k = 0; k < 4; k++) {
        h ^= in[k] + 0x7f4a7c15u + (h << 6) + (h >> 2);
        h ^= h >> 16;
        h *= 0x7feb352du;
        h ^= h >> 15;
        h *= 0x846ca68bu;
        h ^= h >> 16;
    }
    return h;
}

float camera_hash01(uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
    return (float)(camera_hash(a, b, c, d) >> 8) * (1.0f / 16777216.0f);
}

void camera_sample(int i, int j, int s, int n, int width, int height, float *x, float *y)
{
    float px = (float)i + 0.5f, py = (float)j + 0.5f;
    if (n > 1) {
        int cols = (int)ceil(sqrt((double)n));
        int rows = (n + cols - 1) / cols;
        int cx = s % cols, cy = s / cols;
        float ux = camera_hash01((uint32_t)i, (uint32_t)j, (uint32_t)s, 0x51u);
        float uy = camera_hash01((uint32_t)i, (uint32_t)j, (uint32_t)s, 0xa7u);
        px = (float)i + ((float)cx + ux) / (float)cols;
        py = (float)j + ((float)cy + uy) / (float)rows;
    }
    *x = px / (float)width - 0.5f;
    *y = 0.5f - py / (float)height;
}

void camera_sample_round(int i, int j, int s, int s0, int n, int width, int height, float *x, float *y)
{
    int cols = (int)ceil(sqrt((double)n));
    int rows = (n + cols - 1) / cols;
    int cx = (s - s0) % cols, cy = (s - s0) / cols;
    float ux = camera_hash01((uint32_t)i, (uint32_t)j, (uint32_t)s, 0x51u);
    float uy = camera_hash01((uint32_t)i, (uint32_t)j, (uint32_t)s, 0xa7u);
    float px = (float)i + ((float)cx + ux) / (float)cols;
    float py = (float)j + ((float)cy + uy) / (float)rows;
    *x = px / (float)width - 0.5f;
    *y = 0.5f - py / (float)height;
}

/* cli_frames.c: what the verbs that split work share (docs/scale-out.md):
 * frame ranges "A-B", parts "K/N", output names with a #### frame pattern,
 * the time of a frame, and the fingerprint that ties a brick to the scene
 * it was baked from. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_parse_frames(const char *verb, const char *s, long *a, long *b)
{
    char buf[64];
    const char *dash = s ? strchr(s, '-') : NULL;
    int ok = s && *s && strlen(s) < sizeof buf;
    if (ok && dash) {
        memcpy(buf, s, (size_t)(dash - s));
        buf[dash - s] = '\0';
        ok = cli_parse_int(buf, a) && cli_parse_int(dash + 1, b);
    } else if (ok) {
        ok = cli_parse_int(s, a);
        *b = *a;
    }
    if (!ok || *a < 0 || *b < 0 || *a > CLI_MAX_FRAME || *b > CLI_MAX_FRAME) {
        cli_error(verb, "--frames '%s': expected A-B (or A), whole frame numbers 0..%d", s ? s : "",
                  CLI_MAX_FRAME);
        return 0;
    }
    if (*a > *b) {
        cli_error(verb, "--frames '%s': the range is reversed (%ld > %ld); write %ld-%ld", s, *a, *b, *b,
                  *a);
        return 0;
    }
    return 1;
}

int cli_parse_part(const char *verb, const char *opt, const char *s, long *k, long *n)
{
    const char *slash = s ? strchr(s, '/') : NULL;
    char buf[32];
    int ok = slash && (size_t)(slash - s) < sizeof buf;
    if (ok) {
        memcpy(buf, s, (size_t)(slash - s));
        buf[slash - s] = '\0';
        ok = cli_parse_int(buf, k) && cli_parse_int(slash + 1, n);
    }
    if (!ok || *n < 1 || *n > 1000000) {
        cli_error(verb, "%s '%s': expected K/N with whole numbers, 1 <= K <= N", opt, s ? s : "");
        return 0;
    }
    if (*k < 1 || *k > *n) {
        cli_error(verb, "%s %s: part %ld is outside 1..%ld", opt, s, *k, *n);
        return 0;
    }
    return 1;
}

int cli_has_frame_pattern(const char *path)
{
    const char *slash = strrchr(path, '/');
    return strchr(slash ? slash : path, '#') != NULL;
}

char *cli_frame_path(const char *pattern, long frame)
{
    const char *slash = strrchr(pattern, '/');
    const char *hash = strchr(slash ? slash : pattern, '#');
    size_t len = strlen(pattern);
    char *out = malloc(len + 24);
    if (!out)
        return NULL;
    if (!hash) {
        memcpy(out, pattern, len + 1);
        return out;
    }
    size_t width = strspn(hash, "#");
    size_t pre = (size_t)(hash - pattern);
    memcpy(out, pattern, pre);
    int n = snprintf(out + pre, 24, "%0*ld", (int)width, frame);
    memcpy(out + pre + (size_t)n, hash + width, len - pre - width + 1);
    return out;
}

double cli_frame_time(long frame, double fps) { return (double)frame / fps; }

int cli_scene_fingerprint(const char *verb, const char *scene_path, const char *volume,
                          uint64_t *out)
{
    FILE *f = fopen(scene_path, "rb");
    if (!f) {
        cli_error(verb, "%s: cannot read the scene: %s", scene_path, strerror(errno));
        return 0;
    }
    uint64_t h = 0xcbf29ce484222325ull;
    unsigned char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        for (size_t i = 0; i < n; i++)
            h = (h ^ buf[i]) * 0x100000001b3ull;
    fclose(f);
    for (const unsigned char *p = (const unsigned char *)(volume ? volume : ""); ; p++) {
        h = (h ^ *p) * 0x100000001b3ull;
        if (!*p)
            break;
    }
    *out = h;
    return 1;
}

/* import_sequence.c: finding a numbered file sequence's frames on disk
 * (import_sequence.h). */
#define _XOPEN_SOURCE 700
#include "import_sequence.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The run of '#' in path's file name: its offset and width; 0 if none. */
static int hash_run(const char *path, size_t *at, size_t *width)
{
    const char *name = strrchr(path, '/');
    name = name ? name + 1 : path;
    const char *h = strchr(name, '#');
    if (!h)
        return 0;
    size_t w = 0;
    while (h[w] == '#')
        w++;
    *at = (size_t)(h - path);
    *width = w;
    return 1;
}

int import_is_pattern(const char *path)
{
    size_t at, w;
    return hash_run(path, &at, &w);
}

char *import_sequence_path(const char *pattern, long number)
{
    size_t at, w;
    if (!hash_run(pattern, &at, &w))
        return strdup(pattern);
    char num[32];
    snprintf(num, sizeof num, "%0*ld", (int)w, number);
    size_t n = strlen(pattern) - w + strlen(num) + 1;
    char *out = malloc(n);
    if (!out)
        return NULL;
    snprintf(out, n, "%.*s%s%s", (int)at, pattern, num, pattern + at + w);
    return out;
}

static int by_number(const void *a, const void *b)
{
    long x = ((const import_frame *)a)->number, y = ((const import_frame *)b)->number;
    return (x > y) - (x < y);
}

int import_sequence_list(const char *pattern, import_sequence *seq)
{
    seq->frames = NULL;
    seq->count = 0;
    size_t at, w;
    if (!hash_run(pattern, &at, &w))
        return -2;
    const char *slash = strrchr(pattern, '/');
    size_t dir_len = slash ? (size_t)(slash - pattern) : 0;
    if (memchr(pattern, '#', dir_len) || strchr(pattern + at + w, '#'))
        return -2;
    char *dir = slash ? strndup(pattern, dir_len ? dir_len : 1) : strdup(".");
    if (!dir)
        return -1;
    const char *name = slash ? slash + 1 : pattern;
    size_t pre = at - (size_t)(name - pattern);
    const char *suffix = pattern + at + w;
    size_t suf = strlen(suffix);
    DIR *d = opendir(dir);
    if (!d) {
        int e = errno;
        free(dir);
        errno = e;
        return -1;
    }
    size_t cap = 0;
    struct dirent *de;
    int rc = 0;
    while ((de = readdir(d))) {
        const char *f = de->d_name;
        size_t fl = strlen(f);
        if (fl < pre + w + suf || strncmp(f, name, pre) || strcmp(f + fl - suf, suffix))
            continue;
        size_t nd = fl - pre - suf;
        int digits = 1;
        for (size_t i = 0; i < nd && digits; i++)
            digits = isdigit((unsigned char)f[pre + i]);
        /* exactly the run's width, or wider with no leading zero */
        if (!digits || nd > 18 || (nd > w && f[pre] == '0'))
            continue;
        long number = strtol(f + pre, NULL, 10);
        if (seq->count == cap) {
            size_t nc = cap ? 2 * cap : 64;
            import_frame *nf = realloc(seq->frames, nc * sizeof *nf);
            if (!nf) {
                rc = -1;
                errno = ENOMEM;
                break;
            }
            seq->frames = nf;
            cap = nc;
        }
        char *p = import_sequence_path(pattern, number);
        if (!p) {
            rc = -1;
            errno = ENOMEM;
            break;
        }
        seq->frames[seq->count].number = number;
        seq->frames[seq->count].path = p;
        seq->count++;
    }
    closedir(d);
    free(dir);
    if (rc) {
        import_sequence_free(seq);
        errno = ENOMEM;
        return rc;
    }
    if (seq->count) /* no frames: frames may be NULL, which qsort must not get */
        qsort(seq->frames, seq->count, sizeof *seq->frames, by_number);
    return 0;
}

void import_sequence_free(import_sequence *seq)
{
    for (size_t i = 0; i < seq->count; i++)
        free(seq->frames[i].path);
    free(seq->frames);
    seq->frames = NULL;
    seq->count = 0;
}

/* cli.h: what the wisp command's verbs share.  Each verb lives in
 * cmd_<verb>.c and is one function taking its own argv (argv[0] = verb). */
#ifndef WISP_CLI_H
#define WISP_CLI_H

#include <wisp/wisp.h>

/* Exit codes: 0 success, 1 other failures, 2 bad usage or bad input,
 * 130 cancelled by SIGINT. */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2, CLI_INTERRUPTED = 130 };

int cmd_params(int argc, char **argv);
int cmd_shapes(int argc, char **argv);
int cmd_bake(int argc, char **argv);
int cmd_info(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_export_pov(int argc, char **argv);
int cmd_import(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_farm(int argc, char **argv);

/* Prints "wisp VERB: message" to stderr. */
void cli_error(const char *verb, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Maps a failed library status to an exit code: bad input (invalid argument,
 * parse, out of memory: a resolution too large for the limit) -> 2, cancelled -> 130, anything else -> 1; prints the context's
 * message. */
int cli_status_exit(const char *verb, wisp_context *ctx, wisp_status s);
/* Parses a whole decimal integer or number; returns 0 on junk. */
int cli_parse_int(const char *s, long *out);
int cli_parse_double(const char *s, double *out);
/* Whether s ends in ext (lower case, with the dot), ignoring case. */
int cli_has_ext(const char *s, const char *ext);

/* Whether the output path can be written, checked before long work: a
 * temporary beside it is created and removed at once (an existing device
 * or FIFO is not probed).  Prints "wisp VERB: PATH: cannot create a file
 * there: REASON" (or "is a folder") and returns 0 when it cannot. */
int cli_output_writable(const char *verb, const char *path);

/* SIGINT handling: after cli_install_interrupt(), cli_interrupted() turns
 * true on Ctrl-C; cli_progress is a wisp_progress_fn that cancels then and
 * draws a progress bar on stderr when it is a terminal (user = verb name, or
 * NULL for no bar). */
/* Splitting work (cli_frames.c, docs/scale-out.md). */
#define CLI_MAX_FRAME 99999
/* "A-B" or "A": 0 <= A <= B <= CLI_MAX_FRAME; else a message, 0. */
int cli_parse_frames(const char *verb, const char *s, long *a, long *b);
/* "K/N" for option opt: 1 <= K <= N; else a message, 0. */
int cli_parse_part(const char *verb, const char *opt, const char *s, long *k, long *n);
/* Whether the file name (after the last '/') holds a '#'. */
int cli_has_frame_pattern(const char *path);
/* pattern with its first run of '#' replaced by frame, zero-padded to the
 * run's width (a copy of pattern when it has none); free() it. */
char *cli_frame_path(const char *pattern, long frame);
/* A frame's time in seconds: frame / fps. */
double cli_frame_time(long frame, double fps);
/* FNV-1a 64 of the scene file's bytes and the volume's name; 0 and a
 * message when the file cannot be read. */
int cli_scene_fingerprint(const char *verb, const char *scene_path, const char *volume,
                          uint64_t *out);

/* Writes a baked or merged grid as .df3 (with its side file OUT.df3.json)
 * or .vdb (cli_grid_out.c); returns a CLI exit code after the messages. */
typedef struct cli_df3_choice {
    long bits, pad;
    double scale; /* 0: the grid's maximum */
} cli_df3_choice;
int cli_write_grid(const char *verb, wisp_context *ctx, const wisp_grid *grid, const char *out,
                   const cli_df3_choice *df3, const char *vname, const char *model, double t,
                   int quiet);

/* Tiles of a split render (cli_render_split.c). */
int cli_tile_source(const char *verb, const char *scene_path, const wisp_render_options *opt, long seed,
                    uint64_t *out);
int cli_write_tile(const char *verb, wisp_context *ctx, const wisp_image *img, const char *path, int k, int n,
                   uint64_t source, double t);
int cli_merge_tiles(const char *verb, wisp_context *ctx, const char *const *tiles, size_t n, uint64_t source,
                    wisp_image **out);

void cli_install_interrupt(void);
int cli_interrupted(void);
bool cli_progress(void *user, double done);

#endif

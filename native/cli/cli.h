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
void cli_install_interrupt(void);
int cli_interrupted(void);
bool cli_progress(void *user, double done);

#endif

/* cmd_farm.c: `wisp farm slurm ...`: a sequence bake split by frame and
 * brick, run by Slurm (docs/scale-out.md).  wisp has no scheduler and no
 * daemon of its own: it writes two job files into a job folder and hands
 * them to sbatch.
 *
 *   farm.conf  the bake's settings, as shell variables both scripts source;
 *   bake.sh    an array job, task i = frame A + (i-1) / N, brick (i-1) % N + 1:
 *              `wisp bake --frames F-F --brick K/N --resume` into
 *              bricks/frame_####_bKofN.wbrick (skipped when the frame's
 *              output is already there);
 *   merge.sh   an array job over the frames, after the bake (afterok):
 *              `wisp merge --resume` of the frame's bricks into the output,
 *              then the bricks are removed;
 *   jobs.txt   one line per submission: "bake|merge JOBID ARRAY".
 * Either script runs without Slurm: `bash bake.sh TASK` runs one task,
 * `bash bake.sh` every task in turn (and the same for merge.sh).
 *
 * status reads Slurm's records of every job in jobs.txt (scontrol, which
 * keeps finished jobs for MinJobAge; sacct where accounting runs) and the
 * outputs on disk; resubmit submits only the tasks whose output is neither
 * on disk nor queued, and the merges of the frames not yet done. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"

#define VERB "farm"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: wisp farm slurm bake SCENE.json (--res N[,NY,NZ] | --voxel S) --frames A-B\n"
            "                        -o OUT_####.vdb|.df3 [--bricks N | --brick-mem MB] [--fps F]\n"
            "                        [--dir JOBDIR] [--partition P] [--time-limit T] [--mem MB]\n"
            "                        [--cpus C] [--volume NAME] [--no-submit]\n"
            "       wisp farm slurm render SCENE.json --frames A-B -o OUT_####.png|.exr [--tiles N]\n"
            "                        [--width W] [--height H] [--spp N] [--integrator I] [--seed S]\n"
            "                        [--dir ...] [--partition ...] (the same job options)\n"
            "       wisp farm slurm status JOBDIR\n"
            "       wisp farm slurm resubmit JOBDIR\n"
            "       wisp farm slurm cancel JOBDIR\n"
            "\n"
            "Splits a sequence bake into an array job of frames x bricks and a merge job\n"
            "that runs after it (afterok), writes them as JOBDIR/bake.sh and JOBDIR/merge.sh\n"
            "and submits them with sbatch, printing the job ids.\n"
            "\n"
            "  --bricks N       bricks (slabs of z layers) per frame (default: as few as fit\n"
            "                   --brick-mem)\n"
            "  --brick-mem MB   memory a brick's slab may take (default: half of --mem)\n"
            "  --dir JOBDIR     the job folder, on a file system every node sees\n"
            "                   (default: OUT's folder/wisp_farm)\n"
            "  --partition P    Slurm partition (default: the cluster's default)\n"
            "  --time-limit T   per task, as sbatch --time (default 01:00:00)\n"
            "  --mem MB         memory per task in MB (default 2048; the merge needs the\n"
            "                   whole grid: 4 bytes a voxel, plus one brick)\n"
            "  --cpus C         CPUs per task, also its threads (default 1)\n"
            "  --no-submit      write the job files only\n"
            "\n"
            "status: every frame and brick done, running, pending, failed (with exit code),\n"
            "        from Slurm's records and the files on disk.\n"
            "resubmit: submits only the failed or missing tasks, and their merges.\n"
            "Without Slurm: bash JOBDIR/bake.sh [TASK], then bash JOBDIR/merge.sh [FRAME_TASK].\n"
            "\n"
            "Exit status: 0 done, 2 bad usage, bad input or sbatch missing or failing, 1 other.\n");
}

/* ---- running Slurm's commands ------------------------------------------ */

/* Whether prog is an executable on PATH. */
static int on_path(const char *prog)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    char buf[PATH_MAX];
    for (const char *p = path; *p;) {
        const char *c = strchr(p, ':');
        size_t n = c ? (size_t)(c - p) : strlen(p);
        if (n && n + strlen(prog) + 2 < sizeof buf) {
            memcpy(buf, p, n);
            buf[n] = '/';
            strcpy(buf + n + 1, prog);
            if (access(buf, X_OK) == 0)
                return 1;
        }
        if (!c)
            break;
        p = c + 1;
    }
    return 0;
}

/* Runs argv, collecting stdout and stderr (each NUL-terminated, to free).
 * Returns the exit status, or -1 when it could not run. */
static int run(char *const argv[], char **out, char **err)
{
    int po[2], pe[2];
    *out = *err = NULL;
    if (pipe(po) != 0)
        return -1;
    if (pipe(pe) != 0) {
        close(po[0]);
        close(po[1]);
        return -1;
    }
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        dup2(po[1], 1);
        dup2(pe[1], 2);
        close(po[0]);
        close(pe[0]);
        close(po[1]);
        close(pe[1]);
        execvp(argv[0], argv);
        fprintf(stderr, "%s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(po[1]);
    close(pe[1]);
    size_t cap[2] = {4096, 4096}, len[2] = {0, 0};
    char *buf[2] = {malloc(cap[0]), malloc(cap[1])};
    struct pollfd fds[2] = {{po[0], POLLIN, 0}, {pe[0], POLLIN, 0}};
    int open_fds = 2;
    while (open_fds > 0 && buf[0] && buf[1]) {
        if (poll(fds, 2, -1) < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (int i = 0; i < 2; i++) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            if (len[i] + 4097 > cap[i]) {
                char *nb = realloc(buf[i], cap[i] *= 2);
                if (!nb)
                    break;
                buf[i] = nb;
            }
            ssize_t r = read(fds[i].fd, buf[i] + len[i], 4096);
            if (r <= 0) {
                close(fds[i].fd);
                fds[i].fd = -1;
                open_fds--;
            } else {
                len[i] += (size_t)r;
            }
        }
    }
    for (int i = 0; i < 2; i++)
        if (fds[i].fd >= 0)
            close(fds[i].fd);
    int st = 0;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    if (!buf[0] || !buf[1]) {
        free(buf[0]);
        free(buf[1]);
        return -1;
    }
    buf[0][len[0]] = buf[1][len[1]] = '\0';
    *out = buf[0];
    *err = buf[1];
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

/* ---- the job folder ------------------------------------------------------ */

typedef struct farm {
    char dir[PATH_MAX];
    char scene[PATH_MAX], out[PATH_MAX], wisp[PATH_MAX];
    char kind[8];          /* "bake" or "render" */
    char render_args[512]; /* render: --width/--height/--spp/... tokens, no quoting needed */
    char grid_opt[16], grid_val[64], volume[128];
    long frame_a, frame_b, bricks, cpus, mem;
    double fps;
    char partition[128], time_limit[64];
} farm;

static long frames_of(const farm *f) { return f->frame_b - f->frame_a + 1; }
static long tasks_of(const farm *f) { return frames_of(f) * f->bricks; }

/* Writes s single-quoted for bash. */
static void shell_quote(FILE *fp, const char *s)
{
    fputc('\'', fp);
    for (; *s; s++)
        if (*s == '\'')
            fputs("'\\''", fp);
        else
            fputc(*s, fp);
    fputc('\'', fp);
}

/* The value of KEY='...' in farm.conf (as shell_quote wrote it). */
static int conf_get(const char *text, const char *key, char *out, size_t cap)
{
    size_t kl = strlen(key);
    for (const char *line = text; line && *line; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
        if (strncmp(line, key, kl) || line[kl] != '=')
            continue;
        const char *p = line + kl + 1;
        size_t n = 0;
        int quoted = 0;
        while (*p && *p != '\n') {
            if (*p == '\'') {
                if (quoted && !strncmp(p, "'\\''", 4)) {
                    if (n + 1 < cap)
                        out[n++] = '\'';
                    p += 4;
                    continue;
                }
                quoted = !quoted;
                p++;
                continue;
            }
            if (n + 1 < cap)
                out[n++] = *p;
            p++;
        }
        out[n] = '\0';
        return 1;
    }
    return 0;
}

static int write_text_atomic(const char *path, const char *text, mode_t mode)
{
    char tmp[PATH_MAX + 16];
    snprintf(tmp, sizeof tmp, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(tmp);
    if (fd < 0)
        return errno;
    size_t n = strlen(text);
    int e = write(fd, text, n) == (ssize_t)n && fsync(fd) == 0 ? 0 : (errno ? errno : EIO);
    if (close(fd) != 0 && !e)
        e = errno;
    if (!e && fchmodat(AT_FDCWD, tmp, mode, 0) != 0)
        e = errno;
    if (!e && rename(tmp, path) != 0)
        e = errno;
    if (e)
        unlink(tmp);
    return e;
}

/* Builds a file's text in memory (open_memstream) so it can be written
 * atomically. */
typedef struct text {
    char *buf;
    size_t len;
    FILE *fp;
} text;

static FILE *text_open(text *t)
{
    t->buf = NULL;
    t->len = 0;
    t->fp = open_memstream(&t->buf, &t->len);
    return t->fp;
}

static int text_commit(text *t, const char *path, mode_t mode)
{
    if (fclose(t->fp) != 0) {
        free(t->buf);
        return ENOMEM;
    }
    int e = write_text_atomic(path, t->buf, mode);
    free(t->buf);
    return e;
}

static int write_conf(const farm *f)
{
    text t;
    FILE *fp = text_open(&t);
    if (!fp)
        return ENOMEM;
    const char *slash = strrchr(f->out, '/');
    const char *hash = strchr(slash ? slash : f->out, '#');
    size_t width = strspn(hash, "#");
    char pre[PATH_MAX];
    snprintf(pre, sizeof pre, "%.*s", (int)(hash - f->out), f->out);
    fprintf(fp, "# wisp farm: the settings bake.sh and merge.sh read (docs/scale-out.md)\n");
#define KV(k, v)                                                                                   \
    do {                                                                                           \
        fputs(k "=", fp);                                                                          \
        shell_quote(fp, v);                                                                        \
        fputc('\n', fp);                                                                           \
    } while (0)
    KV("WISP", f->wisp);
    KV("SCENE", f->scene);
    KV("VOLUME", f->volume);
    KV("KIND", f->kind);
    KV("RENDER_ARGS", f->render_args);
    KV("GRID_OPT", f->grid_opt);
    KV("GRID_VAL", f->grid_val);
    KV("OUT", f->out);
    KV("OUT_PRE", pre);
    KV("OUT_POST", hash + width);
    char num[64];
    snprintf(num, sizeof num, "%zu", width);
    KV("WIDTH", num);
    snprintf(num, sizeof num, "%ld", f->frame_a);
    KV("FRAME_A", num);
    snprintf(num, sizeof num, "%ld", f->frame_b);
    KV("FRAME_B", num);
    snprintf(num, sizeof num, "%ld", f->bricks);
    KV("BRICKS", num);
    snprintf(num, sizeof num, "%.17g", f->fps);
    KV("FPS", num);
    snprintf(num, sizeof num, "%ld", f->cpus);
    KV("CPUS", num);
    snprintf(num, sizeof num, "%ld", f->mem);
    KV("MEM", num);
    KV("PARTITION", f->partition);
    KV("TIME_LIMIT", f->time_limit);
#undef KV
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/farm.conf", f->dir);
    return text_commit(&t, path, 0644);
}

static int read_conf(const char *dir, farm *f)
{
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/farm.conf", dir);
    FILE *fp = fopen(path, "r");
    if (!fp) {
        cli_error(VERB, "%s: cannot read it (%s): is %s a job folder of wisp farm slurm?", path,
                  strerror(errno), dir);
        return 0;
    }
    char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = '\0';
    memset(f, 0, sizeof *f);
    snprintf(f->dir, sizeof f->dir, "%s", dir);
    char v[64];
    int ok = conf_get(buf, "WISP", f->wisp, sizeof f->wisp) && conf_get(buf, "SCENE", f->scene, sizeof f->scene) &&
             conf_get(buf, "OUT", f->out, sizeof f->out) && conf_get(buf, "VOLUME", f->volume, sizeof f->volume) &&
             conf_get(buf, "KIND", f->kind, sizeof f->kind) &&
             conf_get(buf, "RENDER_ARGS", f->render_args, sizeof f->render_args) &&
             conf_get(buf, "GRID_OPT", f->grid_opt, sizeof f->grid_opt) &&
             conf_get(buf, "GRID_VAL", f->grid_val, sizeof f->grid_val);
    ok = ok && conf_get(buf, "FRAME_A", v, sizeof v) && cli_parse_int(v, &f->frame_a);
    ok = ok && conf_get(buf, "FRAME_B", v, sizeof v) && cli_parse_int(v, &f->frame_b);
    ok = ok && conf_get(buf, "BRICKS", v, sizeof v) && cli_parse_int(v, &f->bricks) && f->bricks >= 1;
    ok = ok && conf_get(buf, "CPUS", v, sizeof v) && cli_parse_int(v, &f->cpus);
    ok = ok && conf_get(buf, "MEM", v, sizeof v) && cli_parse_int(v, &f->mem);
    ok = ok && conf_get(buf, "FPS", v, sizeof v) && cli_parse_double(v, &f->fps);
    ok = ok && conf_get(buf, "PARTITION", f->partition, sizeof f->partition) &&
         conf_get(buf, "TIME_LIMIT", f->time_limit, sizeof f->time_limit);
    if (!ok || f->frame_a < 0 || f->frame_b < f->frame_a) {
        cli_error(VERB, "%s: not a farm.conf that wisp farm wrote (a setting is missing or out of range)", path);
        return 0;
    }
    return 1;
}

static void sbatch_header(FILE *fp, const farm *f, const char *name, long array)
{
    fprintf(fp, "#!/bin/bash\n#SBATCH --job-name=wisp-%s\n#SBATCH --array=1-%ld\n", name, array);
    if (f->partition[0])
        fprintf(fp, "#SBATCH --partition=%s\n", f->partition);
    fprintf(fp, "#SBATCH --time=%s\n#SBATCH --mem=%ldM\n#SBATCH --cpus-per-task=%ld\n", f->time_limit, f->mem,
            f->cpus);
    fprintf(fp, "#SBATCH --output=%s/logs/%s_%%A_%%a.log\n", f->dir, name);
}

static int write_scripts(const farm *f)
{
    char path[PATH_MAX + 16];
    text t;
    FILE *fp = text_open(&t);
    if (!fp)
        return ENOMEM;
    sbatch_header(fp, f, "bake", tasks_of(f));
    fprintf(fp, "# wisp farm: task i bakes frame FRAME_A + (i-1)/BRICKS, brick (i-1)%%BRICKS + 1.\n"
                "# Without Slurm: bash bake.sh TASK (one task) or bash bake.sh (every task).\n"
                "set -eu\nhere=");
    shell_quote(fp, f->dir);
    fprintf(fp, "\n. \"$here/farm.conf\"\n"
                "task() {\n"
                "  local i=$1 frame brick num final brickfile\n"
                "  frame=$(( FRAME_A + (i - 1) / BRICKS )); brick=$(( (i - 1) %% BRICKS + 1 ))\n"
                "  printf -v num \"%%0${WIDTH}d\" \"$frame\"\n"
                "  final=\"$OUT_PRE$num$OUT_POST\"\n"
                "  if [ -e \"$final\" ]; then echo \"frame $frame: $final is done; brick $brick skipped\"; return 0; fi\n"
                "  brickfile=\"$here/bricks/frame_${num}_b${brick}of${BRICKS}.wbrick\"\n"
                "  if [ \"$KIND\" = render ]; then\n"
                "    mkdir -p -- \"$(dirname -- \"$final\")\"\n"
                "    if [ \"$BRICKS\" = 1 ]; then\n"
                "      echo \"frame $frame -> $final\"\n"
                "      \"$WISP\" render \"$SCENE\" $RENDER_ARGS --frames \"$frame-$frame\" --fps \"$FPS\" "
                "--threads \"$CPUS\" --quiet -o \"$final\"; return\n"
                "    fi\n"
                "    if [ -e \"$brickfile\" ]; then echo \"frame $frame tile $brick is done\"; return 0; fi\n"
                "    echo \"frame $frame tile $brick/$BRICKS -> $brickfile\"\n"
                "    \"$WISP\" render \"$SCENE\" $RENDER_ARGS --frames \"$frame-$frame\" --fps \"$FPS\" "
                "--tile \"$brick/$BRICKS\" --threads \"$CPUS\" --quiet -o \"$brickfile\"; return\n"
                "  fi\n"
                "  if [ \"$BRICKS\" = 1 ]; then  # one brick: the task writes the frame itself\n"
                "    mkdir -p -- \"$(dirname -- \"$final\")\"\n"
                "    rm -f -- \"$final\".tmp.??????\n"
                "    echo \"frame $frame -> $final\"\n"
                "    \"$WISP\" bake \"$SCENE\" ${VOLUME:+--volume \"$VOLUME\"} \"$GRID_OPT\" \"$GRID_VAL\" "
                "--frames \"$frame-$frame\" --fps \"$FPS\" --resume --threads \"$CPUS\" --quiet -o \"$final\"; return\n"
                "  fi\n"
                "  rm -f -- \"$brickfile\".tmp.??????  # a killed task's temporary\n"
                "  echo \"frame $frame brick $brick/$BRICKS -> $brickfile\"\n"
                "  \"$WISP\" bake \"$SCENE\" ${VOLUME:+--volume \"$VOLUME\"} \"$GRID_OPT\" \"$GRID_VAL\" "
                "--frames \"$frame-$frame\" --fps \"$FPS\" --brick \"$brick/$BRICKS\" --resume "
                "--threads \"$CPUS\" --quiet -o \"$brickfile\"\n"
                "}\n"
                "mkdir -p \"$here/bricks\" \"$here/logs\"\n"
                "if [ -n \"${SLURM_ARRAY_TASK_ID:-}\" ]; then task \"$SLURM_ARRAY_TASK_ID\"\n"
                "elif [ $# -gt 0 ]; then task \"$1\"\n"
                "else for ((i = 1; i <= (FRAME_B - FRAME_A + 1) * BRICKS; i++)); do task \"$i\"; done\nfi\n");
    snprintf(path, sizeof path, "%s/bake.sh", f->dir);
    int e = text_commit(&t, path, 0755);
    if (e)
        return e;

    if (!(fp = text_open(&t)))
        return ENOMEM;
    sbatch_header(fp, f, "merge", frames_of(f));
    fprintf(fp, "# wisp farm: task i merges frame FRAME_A + i - 1's bricks into its output.\n"
                "# Without Slurm: bash merge.sh TASK (one frame) or bash merge.sh (every frame).\n"
                "set -eu\nhere=");
    shell_quote(fp, f->dir);
    fprintf(fp, "\n. \"$here/farm.conf\"\n"
                "task() {\n"
                "  local i=$1 frame num final b bricks=()\n"
                "  frame=$(( FRAME_A + i - 1 ))\n"
                "  printf -v num \"%%0${WIDTH}d\" \"$frame\"\n"
                "  final=\"$OUT_PRE$num$OUT_POST\"\n"
                "  for ((b = 1; b <= BRICKS; b++)); do bricks+=(\"$here/bricks/frame_${num}_b${b}of${BRICKS}.wbrick\"); done\n"
                "  echo \"frame $frame: ${#bricks[@]} bricks -> $final\"\n"
                "  mkdir -p -- \"$(dirname -- \"$final\")\"\n"
                "  if [ \"$KIND\" = render ]; then\n"
                "    [ -e \"$final\" ] || \"$WISP\" render \"$SCENE\" $RENDER_ARGS --frames \"$frame-$frame\" "
                "--fps \"$FPS\" --quiet --merge-tiles -o \"$final\" \"${bricks[@]}\"\n"
                "  else\n"
                "    \"$WISP\" merge --resume --quiet -o \"$final\" \"${bricks[@]}\"\n"
                "  fi\n"
                "  rm -f -- \"${bricks[@]}\"\n"
                "}\n"
                "mkdir -p \"$here/logs\"\n"
                "if [ -n \"${SLURM_ARRAY_TASK_ID:-}\" ]; then task \"$SLURM_ARRAY_TASK_ID\"\n"
                "elif [ $# -gt 0 ]; then task \"$1\"\n"
                "else for ((i = 1; i <= FRAME_B - FRAME_A + 1; i++)); do task \"$i\"; done\nfi\n");
    snprintf(path, sizeof path, "%s/merge.sh", f->dir);
    return text_commit(&t, path, 0755);
}

/* ---- what is done ---------------------------------------------------------- */

static void frame_file(const farm *f, long frame, char *out, size_t cap)
{
    char *p = cli_frame_path(f->out, frame);
    snprintf(out, cap, "%s", p ? p : "");
    free(p);
}

static void brick_file(const farm *f, long frame, long brick, char *out, size_t cap)
{
    const char *slash = strrchr(f->out, '/');
    const char *hash = strchr(slash ? slash : f->out, '#');
    int width = (int)strspn(hash, "#");
    snprintf(out, cap, "%s/bricks/frame_%0*ld_b%ldof%ld.wbrick", f->dir, width, frame, brick, f->bricks);
}

/* An output is there when a regular file stands at its name: every file
 * wisp writes appears whole, by rename. */
static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* Slurm's latest word on each task: state names as Slurm spells them. */
typedef struct task_state {
    char state[24];
    char exit_code[16];
    char job[32];
} task_state;

/* Reads "JobState=X" style fields of one scontrol -o line. */
static int field(const char *line, const char *key, char *out, size_t cap)
{
    size_t kl = strlen(key);
    for (const char *p = line; (p = strstr(p, key)); p += kl) {
        if ((p == line || p[-1] == ' ') && p[kl] == '=') {
            const char *v = p + kl + 1;
            size_t n = strcspn(v, " \n");
            snprintf(out, cap, "%.*s", (int)(n < cap ? n : cap - 1), v);
            return 1;
        }
    }
    return 0;
}

/* Fills states[1..count] from every job of kind ("bake" or "merge") in
 * jobs.txt, later submissions overriding earlier ones.  Returns 0 when
 * Slurm's commands are not there. */
static int slurm_states(const farm *f, const char *kind, task_state *states, long count)
{
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/jobs.txt", f->dir);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return 1;
    char line[512];
    int have = on_path("scontrol");
    while (fgets(line, sizeof line, fp)) {
        char k[16], id[32];
        if (sscanf(line, "%15s %31s", k, id) != 2 || strcmp(k, kind))
            continue;
        if (!have)
            continue;
        char *argv[] = {"scontrol", "-o", "show", "job", id, NULL};
        char *out, *err;
        int rc = run(argv, &out, &err);
        if (rc == 0 && out) {
            for (char *l = out; l && *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL) {
                char tid[32], st[24], ec[16], jid[32];
                if (!field(l, "ArrayTaskId", tid, sizeof tid) || !field(l, "JobState", st, sizeof st))
                    continue;
                if (!field(l, "ExitCode", ec, sizeof ec))
                    ec[0] = '\0';
                if (!field(l, "JobId", jid, sizeof jid))
                    jid[0] = '\0';
                /* A pending array's line covers a range ("3-12", "1,4,7-9"). */
                for (char *r = strtok(tid, ","); r; r = strtok(NULL, ",")) {
                    long a = 0, b = 0;
                    char *pct = strchr(r, '%');
                    if (pct)
                        *pct = '\0';
                    if (sscanf(r, "%ld-%ld", &a, &b) != 2)
                        b = a = strtol(r, NULL, 10);
                    for (long i = a; i <= b && i <= count; i++)
                        if (i >= 1) {
                            snprintf(states[i].state, sizeof states[i].state, "%s", st);
                            snprintf(states[i].exit_code, sizeof states[i].exit_code, "%s", ec);
                            snprintf(states[i].job, sizeof states[i].job, "%s_%ld", id, i);
                        }
                }
            }
        }
        free(out);
        free(err);
    }
    fclose(fp);
    return have;
}

static int queued(const task_state *t)
{
    return !strcmp(t->state, "PENDING") || !strcmp(t->state, "RUNNING") || !strcmp(t->state, "CONFIGURING") ||
           !strcmp(t->state, "COMPLETING") || !strcmp(t->state, "REQUEUED") || !strcmp(t->state, "SUSPENDED");
}

/* ---- submission ---------------------------------------------------------- */

/* sbatch --parsable [--array=LIST] [--dependency=...] SCRIPT; *id gets the
 * job id.  Returns a CLI exit code after the messages. */
static int sbatch(const farm *f, const char *script, const char *array, const char *after, char *id, size_t cap)
{
    char path[PATH_MAX + 16], arr[1 << 14], dep[64];
    snprintf(path, sizeof path, "%s/%s", f->dir, script);
    if (!on_path("sbatch")) {
        cli_error(VERB, "sbatch is not on PATH (Slurm's client is not installed here); the job files are "
                        "written: submit them from a machine with Slurm (sbatch %s/bake.sh, then sbatch "
                        "--dependency=afterok:ID %s/merge.sh) or run them here with bash %s/bake.sh && bash "
                        "%s/merge.sh",
                  f->dir, f->dir, f->dir, f->dir);
        return CLI_USAGE;
    }
    char *argv[8];
    int n = 0;
    argv[n++] = "sbatch";
    argv[n++] = "--parsable";
    if (array) {
        snprintf(arr, sizeof arr, "--array=%s", array);
        argv[n++] = arr;
    }
    if (after) {
        snprintf(dep, sizeof dep, "--dependency=afterok:%s", after);
        argv[n++] = dep;
    }
    argv[n++] = path;
    argv[n] = NULL;
    char *out, *err;
    int rc = run(argv, &out, &err);
    if (rc != 0) {
        char *e = err && *err ? err : out && *out ? out : "(no message)";
        size_t l = strlen(e);
        while (l && e[l - 1] == '\n')
            e[--l] = '\0';
        cli_error(VERB, "sbatch %s failed (exit %d): %s", path, rc, e);
        free(out);
        free(err);
        return CLI_USAGE;
    }
    size_t l = strcspn(out, ";\n");
    snprintf(id, cap, "%.*s", (int)l, out);
    free(out);
    free(err);
    char jobs[PATH_MAX + 16];
    snprintf(jobs, sizeof jobs, "%s/jobs.txt", f->dir);
    FILE *fp = fopen(jobs, "a");
    if (!fp || fprintf(fp, "%s %s %s\n", !strcmp(script, "bake.sh") ? "bake" : "merge", id,
                       array ? array : "all") < 0 || fclose(fp) != 0) {
        cli_error(VERB, "%s: cannot record job %s: %s", jobs, id, strerror(errno));
        return CLI_FAIL;
    }
    return CLI_OK;
}

/* Appends i to a Slurm array list ("1,3,7"). */
static void list_add(char *list, size_t cap, long i)
{
    size_t l = strlen(list);
    snprintf(list + l, cap - l, "%s%ld", l ? "," : "", i);
}

/* Submits the bake tasks whose output is neither on disk nor queued, then
 * the merges of the frames not done, after them.  all: the first
 * submission (every task not on disk). */
static int submit_missing(const farm *f, int all)
{
    long nt = tasks_of(f), nf = frames_of(f);
    task_state *bake = calloc((size_t)nt + 1, sizeof *bake);
    task_state *merge = calloc((size_t)nf + 1, sizeof *merge);
    size_t cap = (size_t)nt * 8 + 16;
    char *tasks = calloc(cap, 1), *frames = calloc(cap, 1);
    int rc = CLI_FAIL;
    if (!bake || !merge || !tasks || !frames) {
        cli_error(VERB, "out of memory");
        goto done;
    }
    if (!all) {
        slurm_states(f, "bake", bake, nt);
        slurm_states(f, "merge", merge, nf);
    }
    char p[PATH_MAX + 64];
    long ntasks = 0, nframes = 0;
    for (long fi = 1; fi <= nf; fi++) {
        long frame = f->frame_a + fi - 1;
        frame_file(f, frame, p, sizeof p);
        if (exists(p))
            continue;
        for (long b = 1; b <= f->bricks; b++) {
            long i = (fi - 1) * f->bricks + b;
            brick_file(f, frame, b, p, sizeof p);
            if (!exists(p) && !queued(&bake[i])) {
                list_add(tasks, cap, i);
                ntasks++;
            }
        }
    }
    /* A merge pending behind a bake with a failed task never starts
     * (afterok): when bake tasks are resubmitted, the pending merges are
     * cancelled and submitted again after the new bake. */
    if (!all && ntasks > 0 && on_path("scancel")) {
        char jobs[PATH_MAX + 16], line[512];
        snprintf(jobs, sizeof jobs, "%s/jobs.txt", f->dir);
        FILE *fp = fopen(jobs, "r");
        while (fp && fgets(line, sizeof line, fp)) {
            char k[16], id[32];
            if (sscanf(line, "%15s %31s", k, id) == 2 && !strcmp(k, "merge")) {
                char *argv[] = {"scancel", "--state=PENDING", id, NULL};
                char *o, *e;
                run(argv, &o, &e);
                free(o);
                free(e);
            }
        }
        if (fp)
            fclose(fp);
        for (long fi = 1; fi <= nf; fi++)
            if (!strcmp(merge[fi].state, "PENDING"))
                merge[fi].state[0] = '\0';
    }
    /* One brick or tile per frame: the task writes the frame itself, no merge. */
    for (long fi = 1; fi <= nf && f->bricks > 1; fi++) {
        frame_file(f, f->frame_a + fi - 1, p, sizeof p);
        if (!exists(p) && !queued(&merge[fi])) {
            list_add(frames, cap, fi);
            nframes++;
        }
    }
    if (ntasks == 0 && nframes == 0) {
        printf("nothing to submit: every frame is done or queued\n");
        rc = CLI_OK;
        goto done;
    }
    char bake_id[64] = "", merge_id[64] = "";
    if (ntasks > 0 && (rc = sbatch(f, "bake.sh", all ? NULL : tasks, NULL, bake_id, sizeof bake_id)) != CLI_OK)
        goto done;
    if (ntasks > 0)
        printf("bake job %s: %ld task%s (%s)\n", bake_id, ntasks, ntasks == 1 ? "" : "s", tasks);
    if (nframes > 0 &&
        (rc = sbatch(f, "merge.sh", all ? NULL : frames, ntasks > 0 ? bake_id : NULL, merge_id, sizeof merge_id)) !=
            CLI_OK)
        goto done;
    if (nframes > 0)
        printf("merge job %s: %ld frame%s (%s)%s%s\n", merge_id, nframes, nframes == 1 ? "" : "s", frames,
               ntasks > 0 ? " after " : "", ntasks > 0 ? bake_id : "");
    rc = CLI_OK;
done:
    free(bake);
    free(merge);
    free(tasks);
    free(frames);
    return rc;
}

/* ---- the sub-verbs ------------------------------------------------------- */

static int status(const farm *f)
{
    long nt = tasks_of(f), nf = frames_of(f);
    task_state *bake = calloc((size_t)nt + 1, sizeof *bake);
    task_state *merge = calloc((size_t)nf + 1, sizeof *merge);
    if (!bake || !merge) {
        free(bake);
        free(merge);
        cli_error(VERB, "out of memory");
        return CLI_FAIL;
    }
    int slurm = slurm_states(f, "bake", bake, nt) && slurm_states(f, "merge", merge, nf);
    long done = 0, running = 0, failed = 0, pending = 0, missing = 0;
    char p[PATH_MAX + 64];
    for (long fi = 1; fi <= nf; fi++) {
        long frame = f->frame_a + fi - 1;
        frame_file(f, frame, p, sizeof p);
        if (exists(p)) {
            printf("frame %ld: done (%s)\n", frame, p);
            done++;
            continue;
        }
        int fr = 0, ff = 0, fp = 0;
        for (long b = 1; b <= f->bricks; b++) {
            long i = (fi - 1) * f->bricks + b;
            task_state *t = &bake[i];
            brick_file(f, frame, b, p, sizeof p);
            const char *what = exists(p)                     ? "done"
                               : !strcmp(t->state, "RUNNING") ? "running"
                               : queued(t)                    ? "pending"
                               : t->state[0] && strcmp(t->state, "COMPLETED") ? "failed"
                                                                              : "missing";
            if (!strcmp(what, "failed")) {
                ff = 1;
                printf("frame %ld brick %ld/%ld: failed (%s, exit %s, job %s)\n", frame, b, f->bricks, t->state,
                       t->exit_code, t->job);
            } else {
                printf("frame %ld brick %ld/%ld: %s\n", frame, b, f->bricks, what);
                fr |= !strcmp(what, "running");
                fp |= !strcmp(what, "pending");
            }
        }
        task_state *m = &merge[fi];
        if (!strcmp(m->state, "RUNNING"))
            fr = 1;
        else if (m->state[0] && !queued(m) && strcmp(m->state, "COMPLETED") && strcmp(m->state, "CANCELLED")) {
            ff = 1;
            printf("frame %ld merge: failed (%s, exit %s, job %s)\n", frame, m->state, m->exit_code, m->job);
        } else if (queued(m))
            fp = 1;
        if (ff)
            failed++;
        else if (fr)
            running++;
        else if (fp)
            pending++;
        else
            missing++;
    }
    printf("frames: %ld done, %ld running, %ld pending, %ld failed, %ld missing (of %ld)%s\n", done, running,
           pending, failed, missing, nf, slurm ? "" : "; Slurm's commands are not here: from the files alone");
    free(bake);
    free(merge);
    return CLI_OK;
}

static int cancel(const farm *f)
{
    char jobs[PATH_MAX + 16], line[512];
    snprintf(jobs, sizeof jobs, "%s/jobs.txt", f->dir);
    if (!on_path("scancel")) {
        cli_error(VERB, "scancel is not on PATH (Slurm's client is not installed here)");
        return CLI_USAGE;
    }
    FILE *fp = fopen(jobs, "r");
    if (!fp) {
        printf("no jobs submitted from %s\n", f->dir);
        return CLI_OK;
    }
    int rc = CLI_OK;
    while (fgets(line, sizeof line, fp)) {
        char k[16], id[32];
        if (sscanf(line, "%15s %31s", k, id) != 2)
            continue;
        char *argv[] = {"scancel", id, NULL};
        char *o, *e;
        int r = run(argv, &o, &e);
        if (r != 0) {
            cli_error(VERB, "scancel %s: %s", id, e ? e : "");
            rc = CLI_FAIL;
        } else {
            printf("cancelled %s job %s\n", k, id);
        }
        free(o);
        free(e);
    }
    fclose(fp);
    return rc;
}

static int absolute(const char *verb, const char *in, char *out, size_t cap)
{
    if (in[0] == '/') {
        snprintf(out, cap, "%s", in);
        return 1;
    }
    char cwd[PATH_MAX];
    if (!getcwd(cwd, sizeof cwd)) {
        cli_error(verb, "cannot read the current folder: %s", strerror(errno));
        return 0;
    }
    if ((size_t)snprintf(out, cap, "%s/%s", cwd, in) >= cap) {
        cli_error(verb, "%s: the path is too long", in);
        return 0;
    }
    return 1;
}

static int self_path(char *out, size_t cap)
{
    ssize_t n = readlink("/proc/self/exe", out, cap - 1);
    if (n <= 0)
        return 0;
    out[n] = '\0';
    return 1;
}

static int make_jobs(int argc, char **argv, const char *kind)
{
    farm f;
    memset(&f, 0, sizeof f);
    int render = !strcmp(kind, "render");
    snprintf(f.kind, sizeof f.kind, "%s", kind);
    const char *scene = NULL, *out = NULL, *dir = NULL, *frames = NULL, *res = NULL, *voxel = NULL;
    long bricks = 0, brick_mem = 0;
    int submit = 1;
    f.fps = 24.0;
    f.cpus = 1;
    f.mem = 2048;
    snprintf(f.time_limit, sizeof f.time_limit, "01:00:00");
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int takes = !strcmp(a, "-o") || !strcmp(a, "--output") || !strcmp(a, "--dir") || !strcmp(a, "--frames") ||
                    !strcmp(a, "--res") || !strcmp(a, "--voxel") || !strcmp(a, "--bricks") ||
                    !strcmp(a, "--brick-mem") || !strcmp(a, "--fps") || !strcmp(a, "--partition") ||
                    !strcmp(a, "--time-limit") || !strcmp(a, "--mem") || !strcmp(a, "--cpus") ||
                    !strcmp(a, "--volume") || !strcmp(a, "--tiles") || !strcmp(a, "--width") ||
                    !strcmp(a, "--height") || !strcmp(a, "--spp") || !strcmp(a, "--integrator") ||
                    !strcmp(a, "--seed");
        if (takes && !v) {
            cli_error(VERB, "%s needs a value (see wisp farm --help)", a);
            return CLI_USAGE;
        }
        if (takes)
            i++;
        if (!strcmp(a, "--no-submit")) {
            submit = 0;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            out = v;
        } else if (!strcmp(a, "--dir")) {
            dir = v;
        } else if (!strcmp(a, "--frames")) {
            if (!cli_parse_frames(VERB, v, &f.frame_a, &f.frame_b))
                return CLI_USAGE;
            frames = v;
        } else if (!strcmp(a, "--res")) {
            res = v;
        } else if (!strcmp(a, "--voxel")) {
            voxel = v;
        } else if (render && (!strcmp(a, "--width") || !strcmp(a, "--height") || !strcmp(a, "--spp") ||
                              !strcmp(a, "--seed") || !strcmp(a, "--integrator"))) {
            /* Passed on to wisp render, which checks the values; only words
             * that need no quoting in the job files. */
            if (!*v || strspn(v, "abcdefghijklmnopqrstuvwxyz0123456789") != strlen(v) ||
                strlen(f.render_args) + strlen(a) + strlen(v) + 3 >= sizeof f.render_args) {
                cli_error(VERB, "%s '%s': expected a number or a word", a, v);
                return CLI_USAGE;
            }
            size_t l = strlen(f.render_args);
            snprintf(f.render_args + l, sizeof f.render_args - l, "%s%s %s", l ? " " : "", a, v);
        } else if (render && !strcmp(a, "--tiles")) {
            long n;
            if (!cli_parse_int(v, &n) || n < 1 || n > 65536) {
                cli_error(VERB, "--tiles %s: expected a whole number 1..65536", v);
                return CLI_USAGE;
            }
            bricks = n;
        } else if (!render && !strcmp(a, "--tiles")) {
            cli_error(VERB, "--tiles is for a render; a bake splits into --bricks");
            return CLI_USAGE;
        } else if (!strcmp(a, "--volume")) {
            snprintf(f.volume, sizeof f.volume, "%s", v);
        } else if (!strcmp(a, "--bricks") || !strcmp(a, "--brick-mem") || !strcmp(a, "--mem") ||
                   !strcmp(a, "--cpus")) {
            long n;
            if (!cli_parse_int(v, &n) || n < 1 || n > 100000000) {
                cli_error(VERB, "%s %s: expected a whole number >= 1", a, v);
                return CLI_USAGE;
            }
            *(!strcmp(a, "--bricks") ? &bricks : !strcmp(a, "--brick-mem") ? &brick_mem
                                              : !strcmp(a, "--mem")         ? &f.mem
                                                                            : &f.cpus) = n;
        } else if (!strcmp(a, "--fps")) {
            if (!cli_parse_double(v, &f.fps) || !(f.fps > 0) || f.fps > 1e6) {
                cli_error(VERB, "--fps %s: expected frames per second > 0", v);
                return CLI_USAGE;
            }
        } else if (!strcmp(a, "--partition")) {
            if (!*v || strcspn(v, " \n'\"$`\\") != strlen(v)) {
                cli_error(VERB, "--partition '%s': expected a partition name", v);
                return CLI_USAGE;
            }
            snprintf(f.partition, sizeof f.partition, "%s", v);
        } else if (!strcmp(a, "--time-limit")) {
            if (!*v || strspn(v, "0123456789:-") != strlen(v)) {
                cli_error(VERB, "--time-limit '%s': expected a Slurm time such as 30, 01:00:00 or 1-00:00:00", v);
                return CLI_USAGE;
            }
            snprintf(f.time_limit, sizeof f.time_limit, "%s", v);
        } else if (a[0] == '-' && a[1]) {
            cli_error(VERB, "unknown option '%s' (see wisp farm --help)", a);
            return CLI_USAGE;
        } else if (scene) {
            cli_error(VERB, "one scene at a time (got '%s' and '%s')", scene, a);
            return CLI_USAGE;
        } else {
            scene = a;
        }
    }
    if (render && (res || voxel)) {
        cli_error(VERB, "--res and --voxel are for a bake; a render's size is --width and --height");
        return CLI_USAGE;
    }
    if (render && scene && out && frames) {
        if (!cli_has_frame_pattern(out) ||
            (!cli_has_ext(out, ".png") && !cli_has_ext(out, ".exr") && !cli_has_ext(out, ".pfm"))) {
            cli_error(VERB, "-o %s: expected a .png, .exr or .pfm name with a #### frame pattern", out);
            return CLI_USAGE;
        }
        res = "1"; /* no grid: the checks below see a size */
    }
    if (!scene || !out || !frames || !res == !voxel) {
        cli_error(VERB, "%s", !scene ? "which scene? (see wisp farm --help)"
                              : !out ? "no output: give -o OUT_####.vdb"
                              : !frames ? "give the frames: --frames A-B"
                                        : "give the grid size: --res N[,NY,NZ] or --voxel SIZE (one of them)");
        return CLI_USAGE;
    }
    if (!render && (!cli_has_frame_pattern(out) || (!cli_has_ext(out, ".vdb") && !cli_has_ext(out, ".df3")))) {
        cli_error(VERB, "-o %s: expected a .vdb or .df3 name with a #### frame pattern (cloud_####.vdb)", out);
        return CLI_USAGE;
    }
    if (access(scene, R_OK) != 0) {
        cli_error(VERB, "%s: cannot read the scene: %s", scene, strerror(errno));
        return CLI_USAGE;
    }
    if (!render) {
        snprintf(f.grid_opt, sizeof f.grid_opt, "%s", res ? "--res" : "--voxel");
        snprintf(f.grid_val, sizeof f.grid_val, "%s", res ? res : voxel);
    } else {
        res = NULL;
        if (bricks == 0)
            bricks = 1;
    }
    if (!absolute(VERB, scene, f.scene, sizeof f.scene) || !absolute(VERB, out, f.out, sizeof f.out))
        return CLI_USAGE;
    if (!self_path(f.wisp, sizeof f.wisp)) {
        cli_error(VERB, "cannot find this wisp's own path (/proc/self/exe)");
        return CLI_FAIL;
    }
    if (dir) {
        if (!absolute(VERB, dir, f.dir, sizeof f.dir))
            return CLI_USAGE;
    } else {
        const char *slash = strrchr(f.out, '/');
        snprintf(f.dir, sizeof f.dir, "%.*s/wisp_farm", (int)(slash - f.out), f.out);
    }
    /* Bricks: as given, else as few slabs as fit the memory budget, from
     * the grid's z layers (a dry bake of brick 1/1 would load the scene;
     * the size of a --res grid is known without it). */
    long nz = 0;
    if (res) {
        const char *last = strrchr(res, ',');
        if (!cli_parse_int(last ? last + 1 : res, &nz) || nz < 1) {
            cli_error(VERB, "--res %s: expected N or NX,NY,NZ with whole numbers >= 1", res);
            return CLI_USAGE;
        }
    }
    if (bricks == 0) {
        /* As few slabs as keep the largest, ceil(nz / N) layers of nx ny
         * floats, within the budget: N = ceil(nz / layers that fit).  With
         * --voxel the size is known only once the scene is read: one brick
         * unless --bricks says otherwise. */
        double budget = (double)(brick_mem ? brick_mem : f.mem / 2) * 1048576.0;
        bricks = 1;
        if (res) {
            long d[3] = {0, 0, 0};
            if (sscanf(res, "%ld,%ld,%ld", &d[0], &d[1], &d[2]) != 3)
                d[0] = d[1] = d[2] = nz;
            double layer = (double)d[0] * (double)d[1] * 4.0;
            double fit = budget / layer < 1 ? 1 : (double)(long)(budget / layer);
            double n = (double)nz / fit;
            bricks = (long)n < n ? (long)n + 1 : (long)n;
            if (bricks < 1)
                bricks = 1;
        }
    }
    if (!render && nz && bricks > nz) {
        cli_error(VERB, "--bricks %ld: the grid has %ld z layers, so at most %ld bricks", bricks, nz, nz);
        return CLI_USAGE;
    }
    f.bricks = bricks;
    char sub[PATH_MAX + 16];
    /* The job folder and its parents, as mkdir -p. */
    for (char *p = f.dir + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            mkdir(f.dir, 0755);
            *p = '/';
        }
    if (mkdir(f.dir, 0755) != 0 && errno != EEXIST) {
        cli_error(VERB, "--dir %s: cannot make the job folder: %s", f.dir, strerror(errno));
        return CLI_USAGE;
    }
    snprintf(sub, sizeof sub, "%s/logs", f.dir);
    mkdir(sub, 0755);
    snprintf(sub, sizeof sub, "%s/bricks", f.dir);
    mkdir(sub, 0755);
    int e = write_conf(&f);
    if (!e)
        e = write_scripts(&f);
    if (e) {
        cli_error(VERB, "%s: cannot write the job files: %s", f.dir, strerror(e));
        return CLI_USAGE;
    }
    printf("job files: %s/bake.sh (%ld tasks: %ld frames x %ld %s), %s/merge.sh (%ld frames)\n", f.dir,
           tasks_of(&f), frames_of(&f), f.bricks, render ? "tiles" : "bricks", f.dir, frames_of(&f));
    if (!submit) {
        if (f.bricks == 1)
            printf("not submitted: sbatch %s/bake.sh (one %s per frame: each task writes its frame, no merge)\n",
                   f.dir, render ? "tile" : "brick");
        else
            printf("not submitted: sbatch %s/bake.sh, then sbatch --dependency=afterok:ID %s/merge.sh\n", f.dir,
                   f.dir);
        return CLI_OK;
    }
    return submit_missing(&f, 1);
}

int cmd_farm(int argc, char **argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        usage(stdout);
        return CLI_OK;
    }
    if (argc < 3 || strcmp(argv[1], "slurm")) {
        cli_error(VERB, "expected: wisp farm slurm bake|render|status|resubmit|cancel ... (see wisp farm --help)");
        return CLI_USAGE;
    }
    const char *sub = argv[2];
    if (!strcmp(sub, "bake") || !strcmp(sub, "render"))
        return make_jobs(argc - 3, argv + 3, sub);
    if (!strcmp(sub, "status") || !strcmp(sub, "resubmit") || !strcmp(sub, "cancel")) {
        if (argc != 4) {
            cli_error(VERB, "wisp farm slurm %s JOBDIR: one job folder", sub);
            return CLI_USAGE;
        }
        farm f;
        if (!read_conf(argv[3], &f))
            return CLI_USAGE;
        return !strcmp(sub, "status") ? status(&f) : !strcmp(sub, "cancel") ? cancel(&f) : submit_missing(&f, 0);
    }
    cli_error(VERB, "unknown farm command '%s' (bake, render, status, resubmit, cancel)", sub);
    return CLI_USAGE;
}

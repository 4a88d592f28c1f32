/* ravac_match.c - the command-line tool build/ravac-match: reads two meshes, matches their
   extremities with ravac_match and writes the pairs as TSV.

   Build (from the project root):
     make build/ravac.o
     cc -std=c99 -Wall -Wextra -Wpedantic -Werror -O2 -I. -Iexamples examples/ravac_match.c \
        build/ravac.o -lm -lpthread -o build/ravac-match

   Usage: see kUsage below. Exit status: 0 on success; 1 on bad input (a mesh that does not
   load, a shape ravac refuses, too few extremities, a file that cannot be written); 2 on
   bad arguments.

   Output: a TSV with the header "kind\tsource\ttarget\tconfidence" and one row per pair
   (kind "extremity", then "dense") to --out FILE ("-": stdout); without --out, the header
   and the extremity rows to stdout (../shared/API.md). With --vertex-map, the full vertex
   map. stderr gets a progress line (only when it is a terminal and without --quiet) and,
   after a successful run, a one-line summary. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <float.h>
#include <inttypes.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "mesh_io.h"
#include "picture.h"
#include "ravac.h"

#define PROG "ravac-match"
#define MAX_THREADS 256
#define BAR_WIDTH 24   /* cells of the progress bar */
#define LINE_WIDTH 72  /* characters cleared when the progress line goes away */

static const char kUsage[] =
    "usage: " PROG " SOURCE TARGET [--out PAIRS.tsv] [--vertex-map MAP.txt] [--ply PREFIX]\n"
    "                   [--png FILE]\n"
    "                   [--source-scale H] [--target-scale H] [--ablate voting|pruning|ranking]\n"
    "                   [--handedness] [--numbering-free] [--keep-cut-tips] [--sample-votes]\n"
    "                   [--threads N] [--quiet] [--help]\n"
    "  SOURCE, TARGET    meshes (.obj, .off, .ply); output indices follow their vertex order\n"
    "  --out FILE        write the pairs TSV, extremity and dense rows, to FILE ('-': stdout);\n"
    "                    without --out, the header and the extremity rows go to stdout\n"
    "  --vertex-map FILE write the full vertex map: per source vertex its target or -1\n"
    "  --ply PREFIX      write PREFIX-source.ply (coloured by position) and PREFIX-target.ply\n"
    "                    (the colours moved through the vertex map, grey where none\n"
    "                    arrives), each with a coloured sphere per extremity pair\n"
    "  --png FILE        draw both shapes side by side, the pairs joined by lines\n"
    "  --source-scale H  sampling scale h of the source (default 0 = library default)\n"
    "  --target-scale H  sampling scale h of the target (default 0 = library default)\n"
    "  --ablate WHAT     switch off a stage: voting, pruning or ranking (repeatable)\n"
    "  --threads N       worker threads (default 1); the result does not depend on N\n"
    "  --handedness      tell left from right by the surface's handedness\n"
    "                    (RAVAC_HANDEDNESS; see the README)\n"
    "  --numbering-free  an extremity map that does not depend on the vertex numbering\n"
    "                    (RAVAC_NUMBERING_FREE; see the README)\n"
    "  --keep-cut-tips   the extremities on a cut's rim take part in the extremity map,\n"
    "                    as in the paper (RAVAC_KEEP_CUT_TIPS; see the README)\n"
    "  --sample-votes    the triplet maps' votes read at the target's dense samples, as in\n"
    "                    the paper (RAVAC_SAMPLE_VOTES; see the README)\n"
    "  --quiet           no progress line (the one-line summary is still printed)\n"
    "  --help            this text\n";

/* The parsed command line. */
typedef struct cli_args {
    const char *source_path, *target_path;
    const char *out_path;         /* NULL or "-": stdout */
    const char *vertex_map_path;  /* NULL: not asked for */
    const char *ply_prefix;       /* --ply PREFIX: PREFIX-source.ply, PREFIX-target.ply */
    const char *png_path;         /* --png FILE */
    float source_scale, target_scale;
    unsigned flags;               /* RAVAC_ABLATE_* */
    int threads;
    int quiet;
} cli_args;

enum { PARSE_OK = 0, PARSE_HELP, PARSE_BAD };

/* Everything the library hooks see (hooks.user): threads, progress line, stage clocks. */
typedef struct app_state {
    int threads;
    int show_bar;                 /* stderr is a terminal and not --quiet */
    int bar_drawn;                /* a progress line is on the screen */
    const char *label;            /* "source", "target" or "match" */
    const char *drawn_stage;      /* what the line on the screen shows */
    int drawn_percent;
    const char *stage;            /* current stage of the match, NULL before the first */
    double stage_start;
    double sampling_seconds;      /* the two ravac_shape_create calls */
    double stage_seconds[5];      /* ranking, voting, combining, dense, vertex map */
} app_state;

static const char *const kMatchStages[5] = {"ranking", "voting", "combining", "dense",
                                            "vertex map"};

/* ---- small helpers ----------------------------------------------------------------------- */

/* Seconds on the monotonic clock. */
static double now_seconds(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return 0.0;
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Prints a one-line reason and the usage on stderr; returns PARSE_BAD. */
static int bad_usage(const char *what, const char *arg)
{
    fprintf(stderr, PROG ": %s%s%s\n%s", what, arg ? ": " : "", arg ? arg : "", kUsage);
    return PARSE_BAD;
}

/* Parses a sampling scale: a finite float >= 0 (0 = default). Returns 0 on success. */
static int parse_scale(const char *s, float *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end || errno == ERANGE || !(v >= 0.0 && v <= (double)FLT_MAX)) return 1;
    *out = (float)v;
    return 0;
}

/* Parses a thread count in 1..MAX_THREADS. Returns 0 on success. */
static int parse_threads(const char *s, int *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end || errno == ERANGE || v < 1 || v > MAX_THREADS) return 1;
    *out = (int)v;
    return 0;
}

/* ---- command line ------------------------------------------------------------------------ */

/* Applies one --ablate value. Returns 0, or 1 for an unknown value. */
static int parse_ablate(const char *s, cli_args *a)
{
    if (strcmp(s, "voting") == 0) a->flags |= RAVAC_ABLATE_VOTING;
    else if (strcmp(s, "pruning") == 0) a->flags |= RAVAC_ABLATE_PRUNING;
    else if (strcmp(s, "ranking") == 0) a->flags |= RAVAC_ABLATE_RANKING;
    else return 1;
    return 0;
}

/* Applies one option that takes a value (name without "--"). Returns PARSE_OK or PARSE_BAD. */
static int parse_valued(const char *name, const char *value, cli_args *a)
{
    if (strcmp(name, "out") == 0) a->out_path = value;
    else if (strcmp(name, "vertex-map") == 0) a->vertex_map_path = value;
    else if (strcmp(name, "ply") == 0) a->ply_prefix = value;
    else if (strcmp(name, "png") == 0) a->png_path = value;
    else if (strcmp(name, "source-scale") == 0) {
        if (parse_scale(value, &a->source_scale))
            return bad_usage("--source-scale needs a number >= 0, got", value);
    } else if (strcmp(name, "target-scale") == 0) {
        if (parse_scale(value, &a->target_scale))
            return bad_usage("--target-scale needs a number >= 0, got", value);
    } else if (strcmp(name, "threads") == 0) {
        if (parse_threads(value, &a->threads))
            return bad_usage("--threads needs an integer in 1..256, got", value);
    } else if (strcmp(name, "ablate") == 0) {
        if (parse_ablate(value, a))
            return bad_usage("--ablate needs voting, pruning or ranking, got", value);
    }
    return PARSE_OK;
}

/* 1 if name (without "--") is an option that takes a value. */
static int takes_value(const char *name)
{
    static const char *const names[] = {"out", "vertex-map", "ply", "png", "source-scale",
                                        "target-scale", "ablate", "threads"};
    size_t i;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(name, names[i]) == 0) return 1;
    return 0;
}

/* Handles argv[*i], an option ("--name", "--name VALUE" or "--name=VALUE"); may consume
   the next argument. Returns PARSE_OK, PARSE_HELP or PARSE_BAD. */
static int parse_option(int argc, char **argv, int *i, cli_args *a)
{
    char name[32];
    const char *arg = argv[*i] + 2, *eq = strchr(arg, '=');
    size_t n = eq ? (size_t)(eq - arg) : strlen(arg);
    if (argv[*i][1] != '-' || n == 0 || n >= sizeof name) return bad_usage("unknown option", argv[*i]);
    memcpy(name, arg, n);
    name[n] = 0;
    if (!takes_value(name)) {
        if (eq) return bad_usage("option takes no value", argv[*i]);
        if (strcmp(name, "help") == 0) return PARSE_HELP;
        if (strcmp(name, "quiet") == 0) a->quiet = 1;
        else if (strcmp(name, "handedness") == 0) a->flags |= RAVAC_HANDEDNESS;
        else if (strcmp(name, "numbering-free") == 0) a->flags |= RAVAC_NUMBERING_FREE;
        else if (strcmp(name, "keep-cut-tips") == 0) a->flags |= RAVAC_KEEP_CUT_TIPS;
        else if (strcmp(name, "sample-votes") == 0) a->flags |= RAVAC_SAMPLE_VOTES;
        else return bad_usage("unknown option", argv[*i]);
        return PARSE_OK;
    }
    if (eq) return parse_valued(name, eq + 1, a);
    if (*i + 1 >= argc) return bad_usage("missing value for", argv[*i]);
    *i += 1;
    return parse_valued(name, argv[*i], a);
}

/* Parses the whole command line into a. Returns PARSE_OK, PARSE_HELP or PARSE_BAD. */
static int parse_args(int argc, char **argv, cli_args *a)
{
    int i, positional = 0, options_done = 0, rc;
    memset(a, 0, sizeof *a);
    a->threads = 1;
    for (i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (!options_done && strcmp(s, "--") == 0) {
            options_done = 1;
        } else if (!options_done && s[0] == '-' && s[1] != 0) {
            rc = parse_option(argc, argv, &i, a);
            if (rc != PARSE_OK) return rc;
        } else if (positional < 2) {
            if (positional++ == 0) a->source_path = s;
            else a->target_path = s;
        } else {
            return bad_usage("unexpected argument", s);
        }
    }
    if (positional < 2) return bad_usage("SOURCE and TARGET are required", NULL);
    return PARSE_OK;
}

/* Writes the full vertex map: one line per source vertex, its target vertex or -1.
   Returns 0, or 1 with a message. */
static int write_vertex_map(const char *path, const ravac_correspondence *c,
                            size_t source_vertices)
{
    const uint32_t *map = ravac_correspondence_vertex_map(c);
    FILE *f;
    size_t i;
    int failed;
    if (!map) {
        fprintf(stderr, PROG ": %s: the match has no vertex map\n", path);
        return 1;
    }
    f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, PROG ": %s: cannot create: %s\n", path, strerror(errno));
        return 1;
    }
    for (i = 0; i < source_vertices; i++) {
        if (map[i] == RAVAC_NO_MATCH) fputs("-1\n", f);
        else fprintf(f, "%" PRIu32 "\n", map[i]);
    }
    failed = ferror(f) != 0;
    failed |= fclose(f) != 0;
    if (failed) {
        fprintf(stderr, PROG ": %s: write error: %s\n", path, strerror(errno));
        remove(path);
    }
    return failed;
}

/* ---- threads: the parallel_for hook ------------------------------------------------------ */

/* One parallel_for call: workers pull indices from next under the mutex. */
typedef struct pool_job {
    pthread_mutex_t lock;
    size_t next, count;
    void (*body)(size_t index, void *context);
    void *context;
} pool_job;

/* A worker: runs body on indices taken from the shared counter until none are left. */
static void *pool_worker(void *arg)
{
    pool_job *job = (pool_job *)arg;
    for (;;) {
        size_t i;
        pthread_mutex_lock(&job->lock);
        i = job->next;
        if (i < job->count) job->next++;
        pthread_mutex_unlock(&job->lock);
        if (i >= job->count) return NULL;
        job->body(i, job->context);
    }
}

/* ravac_parallel_for_fn with POSIX threads: the calling thread plus up to threads - 1
   helpers. If a thread (or the mutex) cannot be made, fewer threads do the same work. */
static void threads_parallel_for(size_t count, void (*body)(size_t index, void *context),
                                 void *context, void *user)
{
    const app_state *st = (const app_state *)user;
    pthread_t helpers[MAX_THREADS];
    pool_job job;
    size_t i, want = (size_t)st->threads < count ? (size_t)st->threads : count, started = 0;
    job.next = 0;
    job.count = count;
    job.body = body;
    job.context = context;
    if (want <= 1 || pthread_mutex_init(&job.lock, NULL) != 0) {
        for (i = 0; i < count; i++) body(i, context);
        return;
    }
    while (started + 1 < want && pthread_create(&helpers[started], NULL, pool_worker, &job) == 0)
        started++;
    pool_worker(&job);
    for (i = 0; i < started; i++) pthread_join(helpers[i], NULL);
    pthread_mutex_destroy(&job.lock);
}

/* ---- progress line and stage clocks -------------------------------------------------------- */

/* Removes the progress line from the terminal, if one is drawn. */
static void bar_clear(app_state *st)
{
    if (!st->bar_drawn) return;
    fprintf(stderr, "\r%*s\r", LINE_WIDTH, "");
    fflush(stderr);
    st->bar_drawn = 0;
    st->drawn_stage = NULL;
}

/* Redraws the progress line "label  stage  [####    ]  42%" when stage or percent changed. */
static void bar_draw(app_state *st, float fraction, const char *stage)
{
    char cells[BAR_WIDTH + 1];
    int percent, filled, k;
    if (!(fraction >= 0.0f)) fraction = 0.0f;
    if (fraction > 1.0f) fraction = 1.0f;
    percent = (int)(fraction * 100.0f + 0.5f);
    if (st->bar_drawn && st->drawn_stage == stage && st->drawn_percent == percent) return;
    filled = (int)(fraction * BAR_WIDTH + 0.5f);
    for (k = 0; k < BAR_WIDTH; k++) cells[k] = k < filled ? '#' : ' ';
    cells[BAR_WIDTH] = 0;
    fprintf(stderr, "\r%-6.6s  %-18.18s  [%s] %3d%%", st->label, stage, cells, percent);
    fflush(stderr);
    st->bar_drawn = 1;
    st->drawn_stage = stage;
    st->drawn_percent = percent;
}

/* Ends the current match stage at time t: its seconds go to stage_seconds. */
static void stage_close(app_state *st, double t)
{
    int k;
    if (!st->stage) return;
    for (k = 0; k < 5; k++)
        if (strcmp(st->stage, kMatchStages[k]) == 0) st->stage_seconds[k] += t - st->stage_start;
    st->stage = NULL;
}

/* ravac_progress_fn: times the match stages at their transitions and draws the line. */
static int on_progress(float fraction, const char *stage, void *user)
{
    app_state *st = (app_state *)user;
    if (!stage) stage = "";
    if (strcmp(st->label, "match") == 0 && (!st->stage || strcmp(st->stage, stage) != 0)) {
        double t = now_seconds();
        stage_close(st, t);
        st->stage = stage;
        st->stage_start = t;
    }
    if (st->show_bar) bar_draw(st, fraction, stage);
    return 0;
}

/* Fills the hooks every options struct carries: progress always, threads if N > 1. */
static void set_hooks(ravac_hooks *hooks, app_state *st)
{
    memset(hooks, 0, sizeof *hooks);
    hooks->progress = on_progress;
    hooks->parallel_for = st->threads > 1 ? threads_parallel_for : NULL;
    hooks->user = st;
}

/* ---- the work ------------------------------------------------------------------------------- */

/* Reads one mesh and analyses it into *out (label "source" or "target"). Returns 0, or 1
   with a one-line message naming the file. */
static int load_shape(const char *path, float scale, const char *label, app_state *st,
                      ravac_shape **out, mesh_io_mesh *keep)
{
    char error[512];
    mesh_io_mesh mesh;
    ravac_mesh_desc desc;
    ravac_shape_options options;
    ravac_status status;
    double t0;
    if (mesh_io_read(path, &mesh, error, sizeof error) != 0) {
        fprintf(stderr, PROG ": %s\n", error);
        return 1;
    }
    memset(&desc, 0, sizeof desc);
    desc.positions = mesh.positions;
    desc.vertex_count = mesh.vertex_count;
    desc.indices = mesh.indices;
    desc.triangle_count = mesh.triangle_count;
    memset(&options, 0, sizeof options);
    options.sampling_scale = scale;
    set_hooks(&options.hooks, st);
    st->label = label;
    t0 = now_seconds();
    status = ravac_shape_create(&desc, &options, out);
    st->sampling_seconds += now_seconds() - t0;
    bar_clear(st);
    if (keep && status == RAVAC_OK) *keep = mesh; /* the pictures need it */
    else mesh_io_free(&mesh);
    if (status == RAVAC_OK) return 0;
    fprintf(stderr, PROG ": %s: %s\n", path, ravac_status_string(status));
    return 1;
}

/* Explains RAVAC_ERROR_TOO_FEW_EXTREMITIES: which shape has fewer than 3 and what to try. */
static void report_too_few(const cli_args *a, const ravac_shape *src, const ravac_shape *tgt)
{
    size_t ns = ravac_shape_extremity_count(src), nt = ravac_shape_extremity_count(tgt);
    if (ns < 3)
        fprintf(stderr, PROG ": %s: only %zu extremities found, matching needs at least 3 "
                        "(try a larger --source-scale)\n", a->source_path, ns);
    else if (nt < 3)
        fprintf(stderr, PROG ": %s: only %zu extremities found, matching needs at least 3 "
                        "(try a larger --target-scale)\n", a->target_path, nt);
    else
        fprintf(stderr, PROG ": %s\n", ravac_status_string(RAVAC_ERROR_TOO_FEW_EXTREMITIES));
}

/* Runs ravac_match with the flags and hooks of the command line, timing its stages.
   Returns 0, or 1 with a message. */
static int match_shapes(const cli_args *a, app_state *st, const ravac_shape *src,
                        const ravac_shape *tgt, ravac_correspondence **out)
{
    ravac_match_options options;
    ravac_status status;
    memset(&options, 0, sizeof options);
    options.flags = a->flags;
    if (!a->vertex_map_path && !a->ply_prefix && !a->png_path)
        options.flags |= RAVAC_NO_FULL_MAP; /* not asked for: skip it */
    set_hooks(&options.hooks, st);
    st->label = "match";
    st->stage = NULL;
    status = ravac_match(src, tgt, &options, out);
    stage_close(st, now_seconds());
    bar_clear(st);
    if (status == RAVAC_OK) return 0;
    if (status == RAVAC_ERROR_TOO_FEW_EXTREMITIES) report_too_few(a, src, tgt);
    else fprintf(stderr, PROG ": matching failed: %s\n", ravac_status_string(status));
    return 1;
}

/* ---- output ----------------------------------------------------------------------------------- */

/* One block of TSV rows: pairs of one kind. */
typedef struct pair_section {
    const char *kind;
    const ravac_pair *pairs;
    size_t count;
} pair_section;

/* Writes the header and one row per pair of the sections (the first only, the extremity
   pairs, unless dense) to f. Returns 0 or 1 (error). */
static int write_tsv(FILE *f, const ravac_correspondence *c, int dense)
{
    const pair_section sections[] = {
        {"extremity", ravac_correspondence_extremities(c), ravac_correspondence_extremity_count(c)},
        {"dense", ravac_correspondence_dense(c), ravac_correspondence_dense_count(c)},
    };
    size_t s, i;
    fputs("kind\tsource\ttarget\tconfidence\n", f);
    for (s = 0; s < (dense ? sizeof sections / sizeof sections[0] : 1); s++)
        for (i = 0; i < sections[s].count; i++) {
            const ravac_pair *p = &sections[s].pairs[i];
            fprintf(f, "%s\t%" PRIu32 "\t%" PRIu32 "\t%.6f\n", sections[s].kind, p->source,
                    p->target, (double)p->confidence);
        }
    return ferror(f) != 0;
}

/* 1 if path a and path b name the same existing file. */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

/* Where the TSV goes: stdout, or a file. */
typedef struct output {
    FILE *f;
    const char *path;  /* NULL for stdout */
    int created;       /* the file did not exist before: removed again if nothing is written */
    int dense;         /* --out given: the dense rows too */
} output;

/* Opens the output before any work, so a bad --out path fails at once: stdout for NULL or
   "-", else the file is created (never over an input mesh). Returns 0, or 1 with a message. */
static int open_output(const cli_args *a, output *o)
{
    struct stat st;
    memset(o, 0, sizeof *o);
    o->f = stdout;
    o->dense = a->out_path != NULL;
    if (!a->out_path || strcmp(a->out_path, "-") == 0) return 0;
    if (same_file(a->out_path, a->source_path) || same_file(a->out_path, a->target_path)) {
        fprintf(stderr, PROG ": %s: --out would overwrite an input mesh\n", a->out_path);
        return 1;
    }
    o->path = a->out_path;
    o->created = stat(o->path, &st) != 0 && errno == ENOENT;
    o->f = fopen(o->path, "w");
    if (o->f) return 0;
    fprintf(stderr, PROG ": %s: cannot create: %s\n", o->path, strerror(errno));
    return 1;
}

/* Writes the pairs TSV (c not NULL) and closes the output (stdout is only flushed). A file
   this run created is removed again when c is NULL (the work failed) or writing failed.
   Returns 0, or 1 (a write error is reported). */
static int close_output(output *o, const ravac_correspondence *c)
{
    int failed = 1;
    if (c) failed = write_tsv(o->f, c, o->dense);
    if (!o->path) failed |= fflush(o->f) != 0;
    else failed |= fclose(o->f) != 0;
    if (!failed) return 0;
    if (c) fprintf(stderr, PROG ": %s: write error: %s\n", o->path ? o->path : "stdout",
                   strerror(errno));
    if (o->created) remove(o->path);
    return 1;
}

/* The one-line summary on stderr. */
static void print_summary(const app_state *st, const ravac_shape *src, const ravac_shape *tgt,
                          const ravac_correspondence *c)
{
    fprintf(stderr,
            "source: %zu vertices, %zu extremities; target: %zu vertices, %zu extremities; "
            "%zu pairs, %zu dense; sampling %.2fs, ranking %.2fs, voting %.2fs, combining "
            "%.2fs, dense %.2fs, vertex map %.2fs\n",
            ravac_shape_vertex_count(src), ravac_shape_extremity_count(src),
            ravac_shape_vertex_count(tgt), ravac_shape_extremity_count(tgt),
            ravac_correspondence_extremity_count(c), ravac_correspondence_dense_count(c),
            st->sampling_seconds, st->stage_seconds[0], st->stage_seconds[1],
            st->stage_seconds[2], st->stage_seconds[3], st->stage_seconds[4]);
}

/* ---- pictures: --ply and --png ---------------------------------------------------------- */

/* The source coloured by position, the target by the colours the vertex map brings (grey
   where nothing arrives), in rgb_s / rgb_t (3 bytes per vertex). Returns 0 or 1. */
static int picture_colors(const mesh_io_mesh *ms, const mesh_io_mesh *mt,
                          const ravac_correspondence *c, unsigned char *rgb_s, unsigned char *rgb_t)
{
    picture_source_colors(ms->positions, ms->vertex_count, rgb_s);
    return picture_transfer(rgb_s, ms->vertex_count, ravac_correspondence_vertex_map(c),
                            mt->vertex_count, mt->indices, mt->triangle_count, 2, rgb_t);
}

/* One PLY: the mesh in its colours and a sphere (pair colour) at each marked vertex. */
static int write_ply_with_spheres(const char *path, const mesh_io_mesh *m, const unsigned char *rgb,
                                  const uint32_t *marks, size_t count)
{
    size_t nv = m->vertex_count, nt = m->triangle_count, i;
    float *pos = (float *)malloc((nv + 42 * count) * 3 * sizeof(float));
    float *centres = (float *)malloc((count + 1) * 3 * sizeof(float)), lo[3], hi[3], diag;
    unsigned char *col = (unsigned char *)malloc((nv + 42 * count) * 3);
    uint32_t *idx = (uint32_t *)malloc((nt + 80 * count) * 3 * sizeof(uint32_t));
    char error[512];
    int failed = 1;
    if (pos && centres && col && idx) {
        memcpy(pos, m->positions, nv * 3 * sizeof(float));
        memcpy(col, rgb, nv * 3);
        memcpy(idx, m->indices, nt * 3 * sizeof(uint32_t));
        for (i = 0; i < count; i++) memcpy(centres + 3 * i, m->positions + 3 * (size_t)marks[i], 3 * sizeof(float));
        picture_bounds(m->positions, nv, lo, hi);
        diag = sqrtf((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
        picture_spheres(centres, count, 0.015f * diag, pos, col, &nv, idx, &nt);
        failed = mesh_io_write_ply(path, pos, col, nv, idx, nt, error, sizeof error) != 0;
        if (failed) fprintf(stderr, PROG ": %s\n", error);
    } else {
        fprintf(stderr, PROG ": %s: out of memory\n", path);
    }
    free(pos);
    free(centres);
    free(col);
    free(idx);
    return failed;
}

/* Writes what --ply and --png ask for. Returns 0, or 1 with a message. */
static int write_pictures(const cli_args *a, const ravac_correspondence *c, const mesh_io_mesh *ms,
                          const mesh_io_mesh *mt)
{
    size_t n = ravac_correspondence_extremity_count(c), i, len;
    const ravac_pair *p = ravac_correspondence_extremities(c);
    unsigned char *rgb_s = (unsigned char *)malloc(ms->vertex_count * 3 + 1);
    unsigned char *rgb_t = (unsigned char *)malloc(mt->vertex_count * 3 + 1);
    uint32_t *sa = (uint32_t *)malloc((n + 1) * sizeof(uint32_t)), *tb = (uint32_t *)malloc((n + 1) * sizeof(uint32_t));
    int failed = !rgb_s || !rgb_t || !sa || !tb || picture_colors(ms, mt, c, rgb_s, rgb_t);
    if (failed) fprintf(stderr, PROG ": out of memory for the pictures\n");
    for (i = 0; !failed && i < n; i++) sa[i] = p[i].source, tb[i] = p[i].target;
    if (!failed && a->ply_prefix) {
        char *path = (char *)malloc((len = strlen(a->ply_prefix)) + 16);
        if (!path) failed = 1;
        if (!failed) {
            sprintf(path, "%s-source.ply", a->ply_prefix);
            failed = write_ply_with_spheres(path, ms, rgb_s, sa, n);
        }
        if (!failed) {
            sprintf(path, "%s-target.ply", a->ply_prefix);
            failed = write_ply_with_spheres(path, mt, rgb_t, tb, n);
        }
        free(path);
    }
    if (!failed && a->png_path) {
        const int height = 600;
        unsigned char *image = (unsigned char *)malloc((size_t)3 * 2 * height * height);
        picture_mesh s, t;
        s.positions = ms->positions, s.vertex_count = ms->vertex_count, s.indices = ms->indices;
        s.triangle_count = ms->triangle_count, s.rgb = rgb_s;
        t.positions = mt->positions, t.vertex_count = mt->vertex_count, t.indices = mt->indices;
        t.triangle_count = mt->triangle_count, t.rgb = rgb_t;
        failed = !image || picture_render(image, height, &s, &t, sa, tb, n);
        if (failed) fprintf(stderr, PROG ": out of memory for the picture\n");
        else if ((failed = picture_write_png(a->png_path, image, 2 * height, height)) != 0)
            fprintf(stderr, PROG ": %s: cannot write: %s\n", a->png_path, strerror(errno));
        free(image);
    }
    free(rgb_s);
    free(rgb_t);
    free(sa);
    free(tb);
    return failed;
}

/* Loads, matches, writes. Frees everything on every path. Returns the exit status. */
static int run(const cli_args *a)
{
    app_state st;
    ravac_shape *src = NULL, *tgt = NULL;
    ravac_correspondence *c = NULL;
    output out;
    mesh_io_mesh ms, mt;
    int ok, pictures = a->ply_prefix || a->png_path;
    memset(&ms, 0, sizeof ms);
    memset(&mt, 0, sizeof mt);
    if (open_output(a, &out)) return 1;
    memset(&st, 0, sizeof st);
    st.threads = a->threads;
    st.show_bar = !a->quiet && isatty(2);
    st.label = "";
    ok = load_shape(a->source_path, a->source_scale, "source", &st, &src, pictures ? &ms : NULL) == 0 &&
         load_shape(a->target_path, a->target_scale, "target", &st, &tgt, pictures ? &mt : NULL) == 0 &&
         match_shapes(a, &st, src, tgt, &c) == 0;
    ok = close_output(&out, ok ? c : NULL) == 0 &&
         (!a->vertex_map_path ||
          write_vertex_map(a->vertex_map_path, c, ravac_shape_vertex_count(src)) == 0) &&
         (!pictures || write_pictures(a, c, &ms, &mt) == 0);
    mesh_io_free(&ms);
    mesh_io_free(&mt);
    if (ok) print_summary(&st, src, tgt, c);
    ravac_correspondence_destroy(c);
    ravac_shape_destroy(tgt);
    ravac_shape_destroy(src);
    return ok ? 0 : 1;
}

/* Parses the arguments, then runs. */
int main(int argc, char **argv)
{
    cli_args args;
    int rc = parse_args(argc, argv, &args);
    if (rc == PARSE_HELP) {
        fputs(kUsage, stdout);
        return 0;
    }
    if (rc != PARSE_OK) return 2;
    return run(&args);
}

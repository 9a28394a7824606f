/* sensitivity: the paper's sensitivity analysis (sections II.G, III.D): m, h, F_mld, F_lat drawn
 * from the config's distributions, the max height of each flight, Sobol indices (Saltelli design)
 * with bootstrap intervals, Spearman correlations, histograms; or the max heights of given rows. */
#include <inttypes.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_mpi.h"
#include "cli_opts.h"
#include "cli_signal.h"
#include "io.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "rocketgym/sim.h"
#include "rocketgym/version.h"
#include "sens_rows.h"

static const char *const TOOL = "sensitivity";

static const struct cli_tool tool;

/* Progress: shown once a study has run this int64_t (s); redrawn this often on a terminal, printed
 * this often otherwise. */
#define PROGRESS_AFTER 2.0

/* The settings, as the options leave them. */
typedef struct settings {
    const char *config, *dir, *rows;
    long samples, threads;
    uint64_t seed;
    int mpi, quiet;
} settings;

#define OFF(f) offsetof(settings, f)
static const cli_option options[] = {
    {"config", "FILE", CLI_TEXT, OFF(config), 0, 0, "builtin:sensitivity",
     "config JSON with a \"sensitivity\" section, or builtin:NAME", 0, NULL},
    {"samples", "N", CLI_LONG, OFF(samples), 1, RG_MAX_SAMPLES, NULL,
     "base samples of the Saltelli design; the study flies N (k + 2) rockets for k varied parameters", 0, NULL},
    {"seed", "S", CLI_U64, OFF(seed), 0, 0, NULL, "seed; sample j draws from seed ^ splitmix64(j)", 0, NULL},
    {"threads", "T", CLI_LONG, OFF(threads), 1, RG_MAX_THREADS, "the online CPUs",
     "worker threads; results do not depend on it", 0, NULL},
    {"out", "DIR", CLI_TEXT, OFF(dir), 0, 0, NULL, "output directory, created if missing", 0, NULL},
    {"rows", "FILE", CLI_TEXT, OFF(rows), 0, 0, NULL,
     "instead of sampling, fly each row of a CSV whose header names m,h,F_mld,F_lat (any order, other columns "
     "ignored) and write DIR/rows.csv with max_height",
     0, NULL},
    {"mpi", NULL, CLI_FLAG, OFF(mpi), 0, 0, NULL,
     "shard the samples over the ranks of mpirun -n P (a build with -DRG_MPI=ON): sample j's stream is (seed, j), "
     "and rank 0 writes files byte-identical to a one-process run's; with --rows, rank 0 flies the rows alone",
     0, NULL},
    {"quiet", NULL, CLI_FLAG, OFF(quiet), 0, 0, NULL, "no progress on stderr", 0, NULL},
};

static void epilog(FILE *f)
{
    fprintf(f,
            "A study still running after %.0f s shows its progress on stderr (samples flown, then bootstrap\n"
            "replicates, with rate and ETA; under --mpi rank 0's share): a bar on a terminal, a plain line\n"
            "every %.0f s otherwise.\n"
            "Writes DIR/samples.csv (sample,matrix,<parameters>,max_height: one row per flight),\n"
            "DIR/summary.json (best flight; per parameter mean, std, Spearman, S1, ST and 95%% intervals),\n"
            "DIR/histograms.csv (variable,bin,lo,hi,count), each atomically; nothing on bad input.\n",
            PROGRESS_AFTER, CLI_PROGRESS_PLAIN);
}

typedef struct bar {
    int quiet, tty, shown; // shown: a line was drawn
    double start, last;    // of the study; of the last line
    double part;           // when the part being told (flights, bootstrap) began
} bar;

/* The study's rg_progress_fn: a bar on a terminal, plain lines otherwise (see usage). */
static void show(void *user, const char *what, int64_t done, int64_t total, int final)
{
    bar *b = user;
    double t = cli_now(), el = t - b->part;
    if (final) // the next part's clock starts now
        b->part = t;
    if (b->quiet || t - b->start < PROGRESS_AFTER ||
        (final ? !b->shown : t - b->last < (b->tty ? CLI_PROGRESS_TTY : CLI_PROGRESS_PLAIN)))
        return;
    b->last = t;
    b->shown = 1;
    double rate = el > 0 ? (double)done / el : 0, eta = rate > 0 ? (double)(total - done) / rate : 0;
    char meter[CLI_METER_SIZE];
    cli_meter(meter, done, total);
    fprintf(stderr, "%s[%s] %" PRId64 "/%" PRId64 " %s  %.0f/s  ETA %d:%02d%s", b->tty ? "\r" : "", meter, done, total,
            what, rate, (int)(eta / 60), (int)eta % 60, b->tty ? (final ? "\n" : "") : "\n");
    fflush(stderr);
}

static int join(char *buf, size_t len, const char *dir, const char *name)
{
    int n = snprintf(buf, len, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= len) {
        cli_error(TOOL, "%s: path too long", dir);
        return -1;
    }
    return 0;
}

static int run_rows(const rg_sens *s, const char *rows_path, const char *dir, int threads)
{
    char err[RG_ERRLEN], path[4096];
    rg_sens_rows rows;
    if (rg_sens_rows_load(rows_path, &rows, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return RG_EXIT_USAGE;
    }
    int status = RG_EXIT_USAGE;
    if (join(path, sizeof path, dir, "rows.csv"))
        goto done;
    int rc = rg_sens_rows_eval(s, &rows, threads);
    if (rc) {
        cli_error(TOOL, "evaluation failed: %s", rg_strerror(rc));
        status = RG_EXIT_FAIL;
        goto done;
    }
    struct stat st;
    cli_hold(); // the directory, registered as it is made, and the library's temporary file: a
                // signal waits for the write to end
    const int made = stat(dir, &st) != 0;
    int slot = made ? cli_temp_add(dir, 1) : -1;
    if (rg_mkdirs(dir, err, sizeof err)) {
        cli_temp_drop(slot);
        cli_release();
        cli_error(TOOL, "%s", err);
        goto done;
    }
    rc = rg_sens_rows_write(&rows, path, err, sizeof err);
    if (rc) {
        cli_error(TOOL, "%s", err);
        if (made)
            rmdir(dir);
        status = RG_EXIT_FAIL;
    }
    cli_temp_drop(slot);
    cli_release();
    if (rc)
        goto done;
    printf("%" PRId64 " rows flown, max heights in %s\n", rows.n, path);
    status = RG_EXIT_OK;
done:
    rg_sens_rows_free(&rows);
    return status;
}

/* The process group of --mpi (one process without it); rank 0 writes and prints. */
static cli_mpi mpi;

static int run_study(const rg_sens *s, int64_t n, uint64_t seed, int threads, const char *dir, int quiet)
{
    char err[RG_ERRLEN];
    rg_sens_result r;
    const int root = mpi.comm.rank == 0;
    struct stat st;
    cli_hold(); // the directory is registered (removed, when still empty, on a signal) as it is made
    const int made = root && stat(dir, &st) != 0; // ours to remove again if nothing lands in it
    const int slot = made ? cli_temp_add(dir, 1) : -1;
    if (root && rg_mkdirs(dir, err, sizeof err)) {
        cli_temp_drop(slot);
        cli_release();
        cli_error(TOOL, "%s", err);
        return RG_EXIT_USAGE;
    }
    cli_release();
    double t0 = cli_now();
    bar b = {quiet || !root, isatty(2), 0, t0, t0, t0};
    rg_sens_opts o = RG_SENS_OPTS_INIT;
    o.threads = threads;
    o.comm = mpi.comm.size > 1 ? &mpi.comm : NULL;
    o.progress = show;
    o.user = &b;
    int rc = rg_sens_run(s, n, seed, &o, &r);
    double t1 = cli_now();
    if (rc) {
        cli_error(TOOL, "study failed: %s", rg_strerror(rc));
        if (made)
            rmdir(dir);
        return RG_EXIT_FAIL;
    }
    if (!root) {
        rg_sens_result_free(&r);
        return RG_EXIT_OK;
    }
    cli_hold(); // the library's temporary files: a signal waits for the write to end
    rc = rg_sens_write(s, &r, dir, err, sizeof err);
    if (rc) {
        cli_error(TOOL, "%s", err);
        if (made)
            rmdir(dir); // empty again: rg_sens_write writes all three files or none
        rg_sens_result_free(&r);
    }
    cli_temp_drop(slot);
    cli_release();
    if (rc)
        return RG_EXIT_FAIL;
    int k = r.k;
    double secs = t1 - t0 > 0 ? t1 - t0 : 1e-9;
    printf("%" PRId64 " samples, %" PRId64
           " flights on %d thread%s x %d process%s in %.3f s: %.0f samples/s, %.0f flights/s\n",
           n, n * (k + 2), threads, threads == 1 ? "" : "s", mpi.comm.size, mpi.comm.size == 1 ? "" : "es", secs,
           (double)n / secs, (double)n * (k + 2) / secs);
    printf("best max height %.4f m; mean %.4f m, std %.4f m\n", r.y[r.best], r.y_mean, r.y_std);
    printf("%-6s %10s %10s %24s %10s %24s\n", "param", "spearman", "S1", "S1 95% CI", "ST", "ST 95% CI");
    for (int i = 0; i < k; i++) {
        const rg_sobol_index *x = &r.index[i];
        printf("%-6s %10.4f %10.4f   [%9.4f, %9.4f] %10.4f   [%9.4f, %9.4f]\n", rg_sens_param_name(rg_sens_id(s, i)),
               r.spearman[i], x->S1, x->S1_lo, x->S1_hi, x->ST, x->ST_lo, x->ST_hi);
    }
    printf("wrote %s/samples.csv, %s/summary.json, %s/histograms.csv\n", dir, dir, dir);
    rg_sens_result_free(&r);
    return RG_EXIT_OK;
}

static int run(void *settings_, const cli_run *r)
{
    settings *a = settings_;
    const char *dir = a->dir;
    char err[RG_ERRLEN];
    int argc = r->argc;
    char **argv = r->argv;
    if (!cli_given(&tool, r, "threads")) {
        long online = sysconf(_SC_NPROCESSORS_ONLN);
        a->threads = online < 1 ? 1 : online > RG_MAX_THREADS ? RG_MAX_THREADS : online;
    }
    if (!*dir) {
        cli_error(TOOL, "--out: empty directory name");
        return cli_usage_error(TOOL);
    }
    // Paths over the system's limits are refused before anything is created or computed.
    if (a->rows ? rg_path_check(dir, "/rows.csv", err, sizeof err) : rg_sens_write(NULL, NULL, dir, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return RG_EXIT_USAGE;
    }
    if (a->rows && cli_given(&tool, r, "samples")) {
        cli_error(TOOL, "--rows flies the given rows; it does not take --samples");
        return cli_usage_error(TOOL);
    }
    cli_mpi_none(&mpi);
    if (a->mpi && cli_mpi_start(TOOL, &argc, &argv, &mpi))
        return RG_EXIT_USAGE;
    rg_model *m = cli_model(TOOL, a->config, "sensitivity");
    if (!m)
        return cli_mpi_exit(&mpi, RG_EXIT_USAGE);
    rg_sens *s = NULL;
    int status = RG_EXIT_USAGE;
    if (rg_sens_create(m, &s, err, sizeof err))
        cli_error(TOOL, "%s", err);
    else if (a->rows)
        status = mpi.comm.rank == 0 ? run_rows(s, a->rows, dir, (int)a->threads) : RG_EXIT_OK;
    else
        status = run_study(s, a->samples, a->seed, (int)a->threads, dir, a->quiet);
    rg_sens_free(s);
    rg_model_free(m);
    return cli_mpi_exit(&mpi, status);
}

static const settings defaults = {.dir = "sensitivity-out", .samples = 1000, .seed = 1};

static const cli_tool tool = {
    TOOL,
    "Usage: sensitivity [--config FILE] [--samples N] [--seed S] [--threads T] [--out DIR]\n"
    "                   [--rows FILE] [--mpi] [--quiet]\n"
    "Global sensitivity of the max height (the largest altitude over a flight of sim.duration s,\n"
    "main engine and lateral thrusters firing) to the config's \"sensitivity\" parameters m (kg),\n"
    "h (m; lateral thrusters at x = h/2), F_mld (N) and F_lat (N).\n",
    options,
    sizeof options / sizeof options[0],
    epilog,
    "internal failure (I/O, threads)",
    NULL,
    &defaults,
    sizeof defaults,
    run,
};

int main(int argc, char **argv) { return cli_main(&tool, argc, argv); }

/* train: learn a firing policy for the take-off task (ARS linear policy, or tabular control). */
#include <inttypes.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_mpi.h"
#include "cli_opts.h"
#include "cli_signal.h"
#include "io.h"
#include "rocketgym/rocketgym.h"

static const char *const TOOL = "train";

static const struct cli_tool tool;

/* The settings, as the options leave them. */
typedef struct settings {
    const char *config, *agent, *out, *resume;
    long episodes, threads, eval_every, eval_episodes;
    uint64_t seed;
    cli_texts sets;
    int quiet, mpi, overwrite;
} settings;

/* --set's hyperparameters, from the trainer's option lists. */
static void set_help(FILE *f)
{
    size_t n = rg_train_help(NULL, 0);
    char *help = malloc(n + 1);
    if (help) {
        rg_train_help(help, n + 1);
        fputs(help, f);
        free(help);
    }
}

#define OFF(f) offsetof(settings, f)
static const cli_option options[] = {
    {"config", "FILE", CLI_TEXT, OFF(config), 0, 0, "builtin:takeoff", "task config JSON or builtin:NAME", CLI_RUN,
     NULL},
    {"agent", "NAME", CLI_TEXT, OFF(agent), 0, 0, NULL, "linear (ARS V2-t) or tabular (Q-learning by default)", CLI_RUN,
     NULL},
    {"episodes", "N", CLI_LONG, OFF(episodes), 1, (double)RG_TRAIN_MAX_EPISODES, "",
     "the budget, required: environment episodes of every kind count, training rollouts, periodic evaluations, and "
     "the final evaluation of the policy and each baseline (M episodes each); training stops when the next "
     "iteration no longer fits",
     CLI_RUN, NULL},
    {"seed", "S", CLI_U64, OFF(seed), 0, 0, NULL,
     "training seed; evaluation seeds derive from it, and never overlap training seeds (their top bit is set; "
     "training seeds' is clear)",
     CLI_RUN, NULL},
    {"threads", "T", CLI_LONG, OFF(threads), 1, RG_MAX_THREADS, NULL,
     "threads stepping environments; results do not depend on it; each thread flies whole episodes of its share "
     "of a round's rollouts",
     0, NULL},
    {"out", "DIR", CLI_TEXT, OFF(out), 0, 0, "runs/<agent>-<seed>",
     "output directory; train holds DIR/.lock while it runs, and another train on DIR exits 2 (\"DIR is in use by "
     "process N\")",
     CLI_RUN, NULL},
    {"overwrite", NULL, CLI_FLAG, OFF(overwrite), 0, 0, NULL,
     "replace the run DIR already holds (without it, a DIR holding a run is refused)", CLI_RUN, NULL},
    {"eval-every", "K", CLI_LONG, OFF(eval_every), 0, (double)RG_TRAIN_MAX_EPISODES, "5000",
     "evaluate and checkpoint every K episodes (0: only at the end)", CLI_RUN, NULL},
    {"eval-episodes", "M", CLI_LONG, OFF(eval_episodes), 1, RG_TRAIN_MAX_EVAL_EPISODES, "100",
     "episodes per evaluation, and held-out seeds of the final one", CLI_RUN, NULL},
    {"set", "KEY=VALUE", CLI_TEXTS, OFF(sets), 0, 0, NULL, "a hyperparameter of the agent (may repeat):", CLI_RUN,
     set_help},
    {"resume", "DIR", CLI_TEXT, OFF(resume), 0, 0, NULL,
     "continue a killed or stopped run from its last checkpoint, with its own settings; it ends bit-identical to "
     "an uninterrupted run",
     0, NULL},
    {"quiet", NULL, CLI_FLAG, OFF(quiet), 0, 0, NULL, "no progress on stderr", 0, NULL},
    {"mpi", NULL, CLI_FLAG, OFF(mpi), 0, 0, NULL,
     "spread the work over the ranks of mpirun -n P (a build with -DRG_MPI=ON): the evaluations' episodes and the "
     "linear agent's rollouts (the tabular agent's rounds run whole on every rank); the policy and every file "
     "equal a one-process run's; only rank 0 writes files and shows progress",
     0, NULL},
};

static void epilog(FILE *f)
{
    fprintf(f, "Writes into DIR, each file atomically (temporary file, then rename) except progress.csv:\n"
               "  policy.json     agent kind, hyperparameters, the embedded config, weights and normalizer or the\n"
               "                  zlib-compressed table, and the trainer state (the checkpoint --resume reads)\n"
               "  progress.csv    episode,return,max_altitude,success,bound,MEASURE,phase, one row per episode,\n"
               "                  appended as episodes end; MEASURE is iteration (linear) or epsilon (tabular);\n"
               "                  --resume cuts it back to the size its checkpoint records\n"
               "  schedules.json  the engines fired per step on each of the M held-out evaluation seeds\n"
               "  summary.json    final evaluation of the policy beside the baselines and the bound\n"
               "Progress (episodes, episodes/s, ETA, recent return and its fraction of the bound) goes to stderr:\n"
               "a bar on a terminal, plain lines otherwise.\n"
               "On SIGINT, SIGTERM or SIGHUP, train stops after the round it is in, says on stderr from which\n"
               "checkpoint --resume continues and how many episodes since it are lost, and ends as killed by\n"
               "the signal; a second signal ends it at once.\n");
}

typedef struct bar {
    int quiet, tty;
    double start, last;
    int64_t start_episodes;
    rg_train_progress now; // the last report
} bar;

/* What show returns to stop the run after a signal (the library's codes are negative). */
enum { STOPPED = 1 };

static int show(void *user, const rg_train_progress *p)
{
    bar *b = user;
    double t = cli_now();
    b->now = *p;
    if (cli_stop_requested())
        return STOPPED;
    if (b->quiet || (!p->final && t - b->last < (b->tty ? CLI_PROGRESS_TTY : CLI_PROGRESS_PLAIN)))
        return 0;
    b->last = t;
    double el = t - b->start, done = (double)(p->episodes_done - b->start_episodes);
    double rate = el > 0 ? done / el : 0, left = (double)(p->episodes_total - p->episodes_done);
    double eta = rate > 0 ? left / rate : 0, frac = p->recent_bound > 0 ? p->recent_return / p->recent_bound : 0;
    char meter[CLI_METER_SIZE];
    cli_meter(meter, p->episodes_done, p->episodes_total);
    fprintf(stderr,
            "%s[%s] %" PRId64 "/%" PRId64 " episodes  %.0f ep/s  ETA %d:%02d  recent return %.1f m (%.3f of bound)%s",
            b->tty ? "\r" : "", meter, p->episodes_done, p->episodes_total, rate, (int)(eta / 60), (int)eta % 60,
            p->recent_return, frac, b->tty ? (p->final ? "\n" : "") : "\n");
    fflush(stderr);
    return 0;
}

/* Says where a run stopped by signal sig stands: the checkpoint a resume continues from, and
 * the episodes since it, which are lost. */
static void stopped(int sig, const char *dir, const rg_train_progress *p)
{
    const int64_t lost = p->episodes_done - p->checkpoint;
    const char *name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
    if (p->checkpoint > 0)
        fprintf(stderr,
                "train: stopped by %s after %" PRId64 " episodes; 'train --resume %s' continues from the checkpoint "
                "at episode %" PRId64 ": the %" PRId64 " episode%s since it are lost\n",
                name, p->episodes_done, dir, p->checkpoint, lost, lost == 1 ? "" : "s");
    else
        fprintf(stderr,
                "train: stopped by %s after %" PRId64
                " episodes, before the first checkpoint (--eval-every): all %" PRId64
                " are lost, and %s cannot be resumed\n",
                name, p->episodes_done, lost, dir);
}

/* Refuses --resume beside a setting of a fresh run (CLI_RUN), naming the options that may go
 * with it. Returns 0 or RG_EXIT_USAGE. */
static int resume_alone(const cli_run *r)
{
    char allowed[256] = "";
    int bad = 0, n = 0, k = 0;
    for (size_t i = 0; i < tool.n_opts; i++)
        if (options[i].flags & CLI_RUN)
            bad |= r->given[i] > 0;
        else if (strcmp(options[i].name, "resume") != 0)
            n++;
    if (!bad)
        return 0;
    for (size_t i = 0; i < tool.n_opts; i++)
        if (!(options[i].flags & CLI_RUN) && strcmp(options[i].name, "resume") != 0) {
            size_t at = strlen(allowed);
            k++;
            snprintf(allowed + at, sizeof allowed - at, "%s--%s",
                     k == 1   ? ""
                     : k == n ? " and "
                              : ", ",
                     options[i].name);
        }
    cli_error(TOOL, "--resume takes its settings from the run; only %s may go with it", allowed);
    return RG_EXIT_USAGE;
}

static int run(void *settings_, const cli_run *r)
{
    const settings *a = settings_;
    const char *agent = a->agent, *resume = a->resume;
    const long episodes = a->episodes, threads = a->threads, eval_every = a->eval_every,
               eval_episodes = a->eval_episodes;
    const uint64_t seed = a->seed;
    int quiet = a->quiet, argc = r->argc;
    char **argv = r->argv;
    char err[RG_ERRLEN], dir[4096];
    rg_model *m = NULL;
    rg_trainer *t = NULL;
    int status = RG_EXIT_USAGE, rc;
    cli_mpi mpi;
    cli_mpi_none(&mpi);
    if (a->mpi && cli_mpi_start(TOOL, &argc, &argv, &mpi))
        return RG_EXIT_USAGE;
    if (mpi.comm.rank != 0)
        quiet = 1;
    // A run directory whose longest file (schedules.json, with its temporary name) would be over
    // the system's path limits is refused before anything is created or trained.
    const char *run_dir = resume ? resume : a->out;
    if (run_dir && rg_path_check(run_dir, "/schedules.json", err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return cli_mpi_exit(&mpi, cli_usage_error(TOOL));
    }
    if (resume) {
        if (resume_alone(r))
            return cli_mpi_exit(&mpi, cli_usage_error(TOOL));
        if ((rc = rg_train_resume(resume, (int)threads, &mpi.comm, &t, err, sizeof err))) {
            cli_error(TOOL, "%s", err);
            return cli_mpi_exit(&mpi, rc == RG_ENOMEM ? RG_EXIT_FAIL : RG_EXIT_USAGE);
        }
        snprintf(dir, sizeof dir, "%s", resume);
        if (rg_train_done(t) && !quiet)
            fprintf(stderr, "train: %s is already complete\n", resume);
    } else {
        int kind = rg_train_agent(agent);
        if (kind < 0) {
            char names[128] = "";
            for (int k = 0; rg_train_agent_name(k); k++)
                snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s",
                         k == 0                       ? ""
                         : rg_train_agent_name(k + 1) ? ", "
                                                      : " or ",
                         rg_train_agent_name(k));
            cli_error(TOOL, "--agent: '%s' is not %s", agent, names);
            return cli_mpi_exit(&mpi, cli_usage_error(TOOL));
        }
        if (episodes < 0) {
            cli_error(TOOL, "--episodes N is required");
            return cli_mpi_exit(&mpi, cli_usage_error(TOOL));
        }
        if (!(m = cli_model(TOOL, a->config, "takeoff")))
            return cli_mpi_exit(&mpi, RG_EXIT_USAGE);
        rg_train_opts o;
        rg_train_defaults(&o, kind);
        o.episodes = episodes;
        o.seed = seed;
        o.threads = (int)threads;
        if (eval_every >= 0)
            o.eval_every = eval_every;
        if (eval_episodes > 0)
            o.eval_episodes = (int)eval_episodes;
        o.set = a->sets.v;
        o.nset = a->sets.n;
        if ((rc = rg_train_create(m, &o, &t, err, sizeof err))) {
            cli_error(TOOL, "%s", err);
            status = rc == RG_ENOMEM || rc == RG_ETHREAD ? RG_EXIT_FAIL : RG_EXIT_USAGE;
            goto done;
        }
        rg_train_set_overwrite(t, a->overwrite);
        if (a->out)
            snprintf(dir, sizeof dir, "%s", a->out);
        else
            snprintf(dir, sizeof dir, "runs/%s-%" PRIu64, agent, seed);
    }
    if (mpi.comm.size > 1 && rg_train_set_comm(t, &mpi.comm)) {
        cli_error(TOOL, "--mpi: the trainer cannot take the ranks");
        goto done;
    }
    if (mpi.comm.rank == 0 && !rg_train_done(t) &&
        rg_mkdirs(dir, err, sizeof err)) { // an output directory that cannot be made is bad input
        cli_error(TOOL, "%s", err);
        goto done;
    }
    bar b = {quiet, isatty(2), cli_now(), 0, 0, {0}};
    b.last = b.start - 100;
    cli_stop_on_signal(); // a signal stops the run after its round, so no file is left half-written
    if ((rc = rg_train_run(t, dir, show, &b, err, sizeof err)) == STOPPED) {
        if (!quiet && b.tty) // end the bar's line
            fputc('\n', stderr);
        stopped(cli_stop_requested(), dir, &b.now);
        rg_train_free(t);
        rg_model_free(m);
        cli_mpi_stop(&mpi);
        cli_die(cli_stop_requested());
    }
    if (rc) {
        cli_error(TOOL, "%s", err);
        status = rc == RG_EINVAL ? RG_EXIT_USAGE : RG_EXIT_FAIL;
        goto done;
    }
    if (!quiet)
        fprintf(stderr,
                "train: done in %.1f s; results in %s/ (policy.json, progress.csv, schedules.json, summary.json)\n",
                cli_now() - b.start, dir);
    if (mpi.comm.rank == 0)
        printf("%s\n", dir);
    status = RG_EXIT_OK;
done:
    rg_train_free(t);
    rg_model_free(m);
    return cli_mpi_exit(&mpi, status);
}

static const settings defaults = {
    .agent = "linear", .episodes = -1, .threads = 1, .eval_every = -1, .eval_episodes = -1};

static const cli_tool tool = {
    TOOL,
    "Usage: train [--config FILE] [--agent NAME] --episodes N [--seed S] [--threads T]\n"
    "             [--out DIR] [--overwrite] [--eval-every K] [--eval-episodes M] [--set KEY=VALUE]...\n"
    "             [--quiet] [--mpi]\n"
    "       train --resume DIR [--threads T] [--quiet] [--mpi]\n"
    "Search for an engine-firing policy that maximizes altitude.\n",
    options,
    sizeof options / sizeof options[0],
    epilog,
    "internal failure (I/O)",
    "(a damaged checkpoint, a directory in use or holding another run included)",
    &defaults,
    sizeof defaults,
    run,
};

int main(int argc, char **argv) { return cli_main(&tool, argc, argv); }

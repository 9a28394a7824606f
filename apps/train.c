/* train: learn a firing policy for the take-off task (ARS linear policy, or tabular control). */
#include <getopt.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_mpi.h"
#include "io.h"
#include "rocketgym/rocketgym.h"

static const char *const TOOL = "train";

static void usage(FILE *f)
{
    char agents[128] = "";
    for (int k = 0; rg_train_agent_name(k); k++)
        snprintf(agents + strlen(agents), sizeof agents - strlen(agents), "%s%s", k ? "|" : "", rg_train_agent_name(k));
    fprintf(f,
            "Usage: train [--config FILE] [--agent %s] --episodes N [--seed S] [--threads T]\n"
            "             [--out DIR] [--overwrite] [--eval-every K] [--eval-episodes M] [--set KEY=VALUE]...\n"
            "             [--quiet]\n"
            "       train --resume DIR [--threads T] [--quiet]\n"
            "Search for an engine-firing policy that maximizes altitude.\n\n"
            "  --config FILE       task config JSON or builtin:NAME (default builtin:takeoff)\n"
            "  --agent NAME        linear (ARS V2-t, default) or tabular (Q-learning by default)\n"
            "  --episodes N        the budget (1 to %lld): environment episodes of every kind count, training\n"
            "                      rollouts, periodic evaluations, and the final evaluation of the policy and each\n"
            "                      baseline (M episodes each); training stops when the next iteration no\n"
            "                      longer fits\n"
            "  --seed S            training seed (default 0); evaluation seeds derive from it, and never\n"
            "                      overlap training seeds (their top bit is set; training seeds' is clear)\n"
            "  --threads T         threads stepping environments, 1-%d (default 1); results do not depend on it;\n"
            "                      each thread flies whole episodes of its share of a round's rollouts\n"
            "  --out DIR           output directory (default runs/<agent>-<seed>); train holds DIR/.lock while\n"
            "                      it runs, and another train on DIR exits 2 (\"DIR is in use by process N\")\n"
            "  --overwrite         replace the run DIR already holds (without it, a DIR holding a run is refused)\n"
            "  --eval-every K      evaluate and checkpoint every K episodes (default 5000; 0: only at the end)\n"
            "  --eval-episodes M   episodes per evaluation, and held-out seeds of the final one (1 to %d,\n"
            "                      default 100)\n"
            "  --set KEY=VALUE     a hyperparameter of the agent:\n",
            agents, (long long)RG_TRAIN_MAX_EPISODES, RG_MAX_THREADS, RG_TRAIN_MAX_EVAL_EPISODES);
    size_t n = rg_train_help(NULL, 0);
    char *help = malloc(n + 1);
    if (help) {
        rg_train_help(help, n + 1);
        fputs(help, f);
        free(help);
    }
    fprintf(f, "  --resume DIR        continue a killed run from its last checkpoint, with its own settings;\n"
               "                      it ends bit-identical to an uninterrupted run\n"
               "  --quiet             no progress on stderr\n"
               "  --mpi               spread the work over the ranks of mpirun -n P (a build with -DRG_MPI=ON):\n"
               "                      the evaluations' episodes and the linear agent's rollouts (the tabular\n"
               "                      agent's rounds run whole on every rank); the policy and every file equal a\n"
               "                      one-process run's; only rank 0 writes files and shows progress\n"
               "  --help, --version\n\n"
               "Writes into DIR, each file atomically (temporary file, then rename) except progress.csv:\n"
               "  policy.json     agent kind, hyperparameters, the embedded config, weights and normalizer or the\n"
               "                  zlib-compressed table, and the trainer state (the checkpoint --resume reads)\n"
               "  progress.csv    episode,return,max_altitude,success,bound,MEASURE,phase, one row per episode,\n"
               "                  appended as episodes end; MEASURE is iteration (linear) or epsilon (tabular);\n"
               "                  --resume cuts it back to the size its checkpoint records\n"
               "  schedules.json  the engines fired per step on each of the M held-out evaluation seeds\n"
               "  summary.json    final evaluation of the policy beside the baselines and the bound\n"
               "Progress (episodes, episodes/s, ETA, recent return and its fraction of the bound) goes to stderr:\n"
               "a bar on a terminal, plain lines otherwise.\n"
               "Exit status: 0 success, 1 internal failure (I/O), 2 bad input or usage (a damaged checkpoint,\n"
               "a directory in use or holding another run included).\n");
}

typedef struct bar {
    int quiet, tty;
    double start, last;
    int64_t start_episodes;
} bar;

static int show(void *user, const rg_train_progress *p)
{
    bar *b = user;
    double t = cli_now();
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

/* Applies one --set KEY=VALUE. Returns 0, or -1 after printing the error. */
static int set_param(rg_train_opts *o, const char *kv)
{
    const char *eq = strchr(kv, '=');
    char key[32], err[RG_ERRLEN];
    if (!eq || eq == kv || (size_t)(eq - kv) >= sizeof key) {
        cli_error(TOOL, "--set: '%s' is not KEY=VALUE", kv);
        return -1;
    }
    memcpy(key, kv, (size_t)(eq - kv));
    key[eq - kv] = '\0';
    if (rg_train_set(o, key, eq + 1, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"config", required_argument, 0, 'c'},
                                         {"agent", required_argument, 0, 'a'},
                                         {"episodes", required_argument, 0, 'e'},
                                         {"seed", required_argument, 0, 's'},
                                         {"threads", required_argument, 0, 't'},
                                         {"out", required_argument, 0, 'o'},
                                         {"eval-every", required_argument, 0, 'k'},
                                         {"eval-episodes", required_argument, 0, 'm'},
                                         {"resume", required_argument, 0, 'r'},
                                         {"quiet", no_argument, 0, 'q'},
                                         {"set", required_argument, 0, 'S'},
                                         {"help", no_argument, 0, 'h'},
                                         {"mpi", no_argument, 0, 'M'},
                                         {"overwrite", no_argument, 0, 'W'},
                                         {"version", no_argument, 0, 'V'},
                                         {0, 0, 0, 0}};
    const char *config = NULL, *agent = "linear", *out = NULL, *resume = NULL;
    const char *sets[64];
    int nsets = 0, quiet = 0, c, other = 0, use_mpi = 0, overwrite = 0;
    long episodes = -1, threads = 0, eval_every = -1, eval_episodes = -1;
    uint64_t seed = 0;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        switch (c) {
        case 'c': config = optarg, other = 1; break;
        case 'a': agent = optarg, other = 1; break;
        case 'e':
            if (cli_long(TOOL, "--episodes", optarg, 1, RG_TRAIN_MAX_EPISODES, &episodes))
                return cli_usage_error(TOOL);
            other = 1;
            break;
        case 's':
            if (cli_u64(TOOL, "--seed", optarg, &seed))
                return cli_usage_error(TOOL);
            other = 1;
            break;
        case 't':
            if (cli_long(TOOL, "--threads", optarg, 1, RG_MAX_THREADS, &threads))
                return cli_usage_error(TOOL);
            break;
        case 'o': out = optarg, other = 1; break;
        case 'k':
            if (cli_long(TOOL, "--eval-every", optarg, 0, RG_TRAIN_MAX_EPISODES, &eval_every))
                return cli_usage_error(TOOL);
            other = 1;
            break;
        case 'm':
            if (cli_long(TOOL, "--eval-episodes", optarg, 1, RG_TRAIN_MAX_EVAL_EPISODES, &eval_episodes))
                return cli_usage_error(TOOL);
            other = 1;
            break;
        case 'r': resume = optarg; break;
        case 'q': quiet = 1; break;
        case 'M': use_mpi = 1; break;
        case 'W': overwrite = 1, other = 1; break;
        case 'S':
            if (nsets == 64) {
                cli_error(TOOL, "too many --set options");
                return cli_usage_error(TOOL);
            }
            sets[nsets++] = optarg, other = 1;
            break;
        case 'h': usage(stdout); return RG_EXIT_OK;
        case 'V': printf("train (rocketgym) %s\n", rg_version()); return RG_EXIT_OK;
        default: return cli_bad_option(TOOL, argv);
        }
    }
    if (cli_no_operands(TOOL, argc, argv))
        return RG_EXIT_USAGE;
    char err[RG_ERRLEN], dir[4096];
    rg_model *m = NULL;
    rg_trainer *t = NULL;
    int status = RG_EXIT_USAGE, rc;
    cli_mpi mpi;
    cli_mpi_none(&mpi);
    if (use_mpi && cli_mpi_start(TOOL, &argc, &argv, &mpi))
        return RG_EXIT_USAGE;
    if (mpi.comm.rank != 0)
        quiet = 1;
    // A run directory whose longest file (schedules.json, with its temporary name) would be over
    // the system's path limits is refused before anything is created or trained.
    const char *run_dir = resume ? resume : out;
    if (run_dir && rg_path_check(run_dir, "/schedules.json", err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return cli_mpi_exit(&mpi, cli_usage_error(TOOL));
    }
    if (resume) {
        if (other) {
            cli_error(TOOL,
                      "--resume takes its settings from the run; only --threads, --quiet and --mpi may go with it");
            return cli_mpi_exit(&mpi, cli_usage_error(TOOL));
        }
        if ((rc = rg_trainer_resume_comm(resume, (int)threads, &mpi.comm, &t, err, sizeof err))) {
            cli_error(TOOL, "%s", err);
            return cli_mpi_exit(&mpi, rc == RG_ENOMEM ? RG_EXIT_FAIL : RG_EXIT_USAGE);
        }
        snprintf(dir, sizeof dir, "%s", resume);
        if (rg_trainer_done(t) && !quiet)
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
        if (!(m = cli_model(TOOL, config, "takeoff")))
            return cli_mpi_exit(&mpi, RG_EXIT_USAGE);
        rg_train_opts o;
        rg_train_defaults(&o, kind, m);
        o.episodes = episodes;
        o.seed = seed;
        o.threads = threads > 0 ? (int)threads : 1;
        if (eval_every >= 0)
            o.eval_every = eval_every;
        if (eval_episodes > 0)
            o.eval_episodes = (int)eval_episodes;
        for (int k = 0; k < nsets; k++)
            if (set_param(&o, sets[k]))
                goto done;
        if ((rc = rg_trainer_create(m, &o, &t, err, sizeof err))) {
            cli_error(TOOL, "%s", err);
            status = rc == RG_ENOMEM || rc == RG_ETHREAD ? RG_EXIT_FAIL : RG_EXIT_USAGE;
            goto done;
        }
        rg_trainer_set_overwrite(t, overwrite);
        if (out)
            snprintf(dir, sizeof dir, "%s", out);
        else
            snprintf(dir, sizeof dir, "runs/%s-%" PRIu64, agent, seed);
    }
    if (mpi.comm.size > 1 && rg_trainer_set_comm(t, &mpi.comm)) {
        cli_error(TOOL, "--mpi: the trainer cannot take the ranks");
        goto done;
    }
    if (mpi.comm.rank == 0 && !rg_trainer_done(t) &&
        rg_mkdirs(dir, err, sizeof err)) { // an output directory that cannot be made is bad input
        cli_error(TOOL, "%s", err);
        goto done;
    }
    bar b = {quiet, isatty(2), cli_now(), 0, 0};
    b.last = b.start - 100;
    if ((rc = rg_trainer_run(t, dir, show, &b, err, sizeof err))) {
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
    rg_trainer_free(t);
    rg_model_free(m);
    return cli_mpi_exit(&mpi, status);
}

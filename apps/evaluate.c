/* evaluate: score a trained policy, recorded schedules or a baseline on held-out episodes. */
#include <inttypes.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "cli_mpi.h"
#include "cli_opts.h"
#include "cli_signal.h"
#include "io.h"
#include "masks.h"
#include "rocketgym/rocketgym.h"
#include "video.h"

static const char *const TOOL = "evaluate";

/* The settings, as the options leave them. */
typedef struct settings {
    const char *policy, *schedule, *baseline, *config, *tasks, *traj, *video;
    long episodes, threads, video_size;
    uint64_t seed;
    int list_tasks, json, mpi;
} settings;

#define OFF(f) offsetof(settings, f)
static const cli_option options[] = {
    {"policy", "FILE", CLI_TEXT, OFF(policy), 0, 0, NULL,
     "a train run's policy.json; the baselines are shown beside it on the same seeds", CLI_ONE_OF, NULL},
    {"schedule", "FILE", CLI_TEXT, OFF(schedule), 0, 0, NULL,
     "a train run's schedules.json: replays each recorded schedule on its own seed (must reproduce the recorded "
     "altitude exactly, else exit 1), then compares open-loop replay (episode seed mod count picks the schedule) "
     "against the closed loop (policy.json beside FILE, or the pd baseline) on fresh seeds",
     CLI_ONE_OF, NULL},
    {"baseline", "NAME", CLI_TEXT, OFF(baseline), 0, 0, NULL, "idle, random, pd, situation1..situation4, alone",
     CLI_ONE_OF, NULL},
    {"list-tasks", NULL, CLI_FLAG, OFF(list_tasks), 0, 0, NULL,
     "print the ladder's rungs, easiest first: name, config, Gymnasium id, its continuous form's config and id "
     "(a box action space; - where a rung has none) and summary (with --json, an array of {\"name\", \"config\", "
     "\"id\", \"continuous\", \"continuous_id\", \"summary\"}, null for none)",
     CLI_ONE_OF, NULL},
    {"tasks", "LIST", CLI_TEXT, OFF(tasks), 0, 0, NULL,
     "score the policy or baseline on each task of LIST (all: every rung; continuous: every rung's continuous "
     "form; or names joined by commas, each a rung's or its continuous form's, e.g. takeoff-air-continuous; see "
     "--list-tasks), one table per task (with --json, one object keyed by task); not with --config, --schedule, "
     "--trajectory-out or --video",
     0, NULL},
    {"config", "FILE", CLI_TEXT, OFF(config), 0, 0,
     "the policy's or schedules' embedded config; builtin:takeoff for a baseline",
     "task config JSON or builtin:NAME; a policy must fit it", 0, NULL},
    {"episodes", "N", CLI_LONG, OFF(episodes), 1, 10000000, NULL, "evaluation episodes", 0, NULL},
    {"seed", "S", CLI_U64, OFF(seed), 0, 0, NULL,
     "evaluation seed: episode j resets with rg_eval_seed(S, j), whose top bit is set, while training seeds "
     "always have it clear: they never overlap",
     0, NULL},
    {"threads", "T", CLI_LONG, OFF(threads), 1, RG_MAX_THREADS, NULL,
     "threads stepping environments; results do not depend on it", 0, NULL},
    {"json", NULL, CLI_FLAG, OFF(json), 0, 0, NULL,
     "print {\"episodes\", \"mean_return\", \"std_return\", \"mean_max_altitude\", \"success_rate\", "
     "\"mean_bound\", \"mean_ceiling\", \"bound_fraction\"} of the evaluated policy (the ceiling: what no "
     "policy's return exceeds); the table's bound and ceiling rows show their mean and spread over the episodes",
     0, NULL},
    {"trajectory-out", "F", CLI_TEXT, OFF(traj), 0, 0, NULL,
     "write the first episode in simulate's CSV format (gzipped if F ends in .gz)", 0, NULL},
    {"video", "FILE", CLI_TEXT, OFF(video), 0, 0, NULL, VIDEO_HELP, 0, NULL},
    {"video-size", "N", CLI_LONG, OFF(video_size), RG_RENDER_MIN_SIZE, RG_RENDER_MAX_SIZE, NULL,
     "frame width and height of --video in pixels", 0, NULL},
    {"mpi", NULL, CLI_FLAG, OFF(mpi), 0, 0, NULL,
     "shard the episodes over the ranks of mpirun -n P (a build with -DRG_MPI=ON); the numbers equal a "
     "one-process run's; rank 0 prints and writes",
     0, NULL},
};

/* The process group of --mpi (one process without it). */
static cli_mpi mpi;

/* rg_evaluate, with the episodes sharded over the ranks under --mpi: the numbers equal a
 * one-process run's. */
static int eval_stats(const rg_policy *p, const rg_model *m, int episodes, uint64_t seed, int threads,
                      rg_eval_stats *st, rg_info *infos)
{
    rg_eval_opts o = RG_EVAL_OPTS_INIT;
    o.threads = threads;
    o.comm = &mpi.comm;
    o.infos = infos;
    return rg_evaluate(p, m, episodes, seed, &o, st);
}

static void print_row(const char *name, const rg_eval_stats *s)
{
    printf("%-12s %10.2f +- %-9.2f %12.2f %9.3f %9.4f\n", name, s->mean_return, s->std_return, s->mean_max_altitude,
           s->success_rate, s->bound_fraction);
}

/* A task of --tasks: a rung of the ladder or its continuous form, by its name, config and
 * Gymnasium id. */
typedef struct task_form {
    const char *name, *config, *id;
} task_form;

/* The table's title; form (may be NULL) names the task it is of. */
static void print_header(const task_form *form, int episodes, uint64_t seed)
{
    if (form)
        printf("%s (%s, %s): ", form->name, form->config, form->id);
    printf("%d held-out episodes, seed %" PRIu64 "\n", episodes, seed);
    printf("%-12s %23s %12s %9s %9s\n", "policy", "return (m)", "max alt (m)", "success", "of bound");
}

/* Prints s as a JSON object, then end. */
static void print_json(const rg_eval_stats *s, const char *end)
{
    printf("{\"episodes\": %d", s->episodes);
    for (int i = 1; i < RG_EVAL_STATS_COUNT; i++) { // 0 is the episodes, an integer
        printf(", \"%s\": ", rg_eval_stats_name(i));
        cli_json_number(rg_eval_stats_value(s, i));
    }
    printf("}%s", end);
}

/* The rows of the bound and the ceiling: the mean and the spread over the n episodes of infos
 * (both vary with the episode's rocket and horizon, whatever the policy). */
static void print_references(const rg_info *infos, int n)
{
    double b = 0, c = 0, vb = 0, vc = 0;
    for (int j = 0; j < n; j++) {
        b += infos[j].bound;
        c += infos[j].ceiling;
    }
    const double mb = n > 0 ? b / n : 0, mc = n > 0 ? c / n : 0;
    for (int j = 0; j < n; j++) {
        vb += (infos[j].bound - mb) * (infos[j].bound - mb);
        vc += (infos[j].ceiling - mc) * (infos[j].ceiling - mc);
    }
    rg_eval_stats row = {n, mb, n > 0 ? sqrt(vb / n) : 0, mb, 1, mb, mc, 1};
    print_row("bound", &row);
    row.mean_return = row.mean_max_altitude = mc;
    row.std_return = n > 0 ? sqrt(vc / n) : 0;
    row.bound_fraction = b > 0 ? c / b : 0;
    print_row("ceiling", &row);
}

/* The wrench of a step whose engines fired for their shares of it (a box's duties): each
 * engine's wrench times its share, in engine order. */
static void shared_wrench(const rg_params *p, const float *share, double F[3], double M[3])
{
    for (int k = 0; k < 3; k++)
        F[k] = M[k] = 0;
    for (int e = 0; e < p->n_engines; e++) {
        double Fe[3], Me[3];
        rg_wrench(p, 1u << e, Fe, Me);
        for (int k = 0; k < 3; k++) {
            F[k] += (double)share[e] * Fe[k];
            M[k] += (double)share[e] * Me[k];
        }
    }
}

/* p with the thrust of env's gimballed engine (the one the space's dimensions of low -1 drive)
 * turned by its angles during the last step. */
static rg_params gimballed(const rg_env *env, const rg_action_space *space, const rg_params *p)
{
    rg_params q = *p;
    double angles[2];
    for (int d = 0; d < space->dims; d++)
        if (space->low[d] < 0.0f && rg_env_gimbal(env, angles) == RG_OK) {
            rg_gimbal_turn(angles, p->force[space->engine[d]], q.force[space->engine[d]]);
            break;
        }
    return q;
}

/* Flies episode 0 of the evaluation seeds with p and writes it as simulate's CSV into f, opened
 * before any work (path names it in notes); commits or aborts f. */
static int write_trajectory(const rg_policy *p, const rg_model *m, uint64_t seed, rg_ofile *f, const char *path)
{
    char err[RG_ERRLEN], names[RG_MAX_ENGINES * (RG_MAX_NAME + 1) + 8];
    rg_env *env;
    float obs[64];
    if (rg_env_create(m, &env, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        rg_ofile_abort(f);
        return RG_EXIT_FAIL;
    }
    uint64_t key = rg_eval_seed(seed, 0);
    rg_info info;
    rg_params par;
    double s[RG_NSTATE], ds[RG_NSTATE], F[3], M[3];
    rg_env_reset(env, key, obs, &info);
    rg_env_state(env, s, &par);
    rg_ofile_printf(f, "t");
    for (int j = 0; j < RG_NSTATE; j++)
        rg_ofile_printf(f, ",%s", rg_state_name(j));
    rg_ofile_printf(f, ",ax,ay,az,ddpsi,ddtheta,ddphi,engines\n");
    uint8_t te = 0, tr = 0;
    uint32_t mask = par.always_on;
    rg_action_space space;
    rg_model_action_space(m, &space);
    float share[RG_MAX_ENGINES] = {0}; // a box's: each engine's share of the step
    for (int e = 0; e < par.n_engines; e++)
        share[e] = (float)((mask >> e) & 1u);
    // Row k holds the state before step k and the engines that fire during it; the last row the
    // final state, with the last engines.
    for (int32_t k = 0;; k++) {
        int stepped = !te && !tr;
        if (stepped) {
            double before[RG_NSTATE];
            memcpy(before, s, sizeof s);
            rg_action action; // the policy's, of its space
            rg_policy_act(p, obs, key, k, &action);
            rg_env_step(env, &action, obs, NULL, &te, &tr, &info);
            mask = info.fired;
            rg_env_intensity(env, share);
            memcpy(s, before, sizeof s);
        }
        int whole = 1; // a discrete step's shares are its mask's bits, but for a throttle's or valves'
        for (int e = 0; e < par.n_engines; e++)
            whole &= share[e] == 0.0f || share[e] == 1.0f;
        if (space.kind == RG_ACTION_BOX || !whole) { // the accelerations of the shares' mean wrench
            const rg_params turned = gimballed(env, &space, &par);
            shared_wrench(&turned, share, F, M);
        } else
            rg_wrench(&par, mask, F, M);
        rg_derivative(&par, F, M, s, ds);
        int finite = 1;
        for (int j = 0; j < RG_NSTATE; j++)
            finite &= isfinite(s[j]) && isfinite(ds[j]);
        if (!finite) { // the episode ended non-finite: the rows stop at the last finite one
            fprintf(stderr, "evaluate: note: %s ends at t = %g s, where the state stopped being finite\n", path,
                    (double)k * rg_model_dt(m));
            break;
        }
        rg_mask_names(m, mask, names, sizeof names);
        rg_ofile_printf(f, "%.10g", (double)k * rg_model_dt(m));
        for (int j = 0; j < RG_NSTATE; j++)
            rg_ofile_printf(f, ",%.12g", s[j]);
        for (int j = RG_VX; j <= RG_VZ; j++)
            rg_ofile_printf(f, ",%.12g", ds[j]);
        for (int j = RG_DPSI; j <= RG_DPHI; j++)
            rg_ofile_printf(f, ",%.12g", ds[j]);
        rg_ofile_printf(f, ",%s\n", names);
        if (!stepped)
            break;
        rg_env_state(env, s, NULL);
    }
    rg_env_free(env);
    if (rg_ofile_commit(f, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return RG_EXIT_FAIL;
    }
    return RG_EXIT_OK;
}

/* Evaluates the baselines on the same seeds and prints their rows. */
static int baselines(const rg_model *m, int episodes, uint64_t seed, int threads)
{
    static const char *const names[] = {"idle", "random", "pd", "situation1", "situation2", "situation3", "situation4"};
    rg_eval_stats s;
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        rg_policy *b;
        if (rg_policy_baseline(m, names[k], &b, NULL, 0))
            continue;
        int rc = eval_stats(b, m, episodes, seed, threads, &s, NULL);
        rg_policy_free(b);
        if (rc) {
            cli_error(TOOL, "evaluating %s: %s", names[k], rg_strerror(rc));
            return RG_EXIT_FAIL;
        }
        if (mpi.comm.rank == 0)
            print_row(names[k], &s);
    }
    return RG_EXIT_OK;
}

/* Replays recorded schedules on their own seeds; returns the count that reproduce exactly. */
static int replay(const rg_policy *sched, const rg_model *m, const char *path, int threads, int *total)
{
    // The recorded seeds are rg_eval_seed(seed, j) of the run; evaluate each on its own seed by
    // running single environments (seed lists are short).
    (void)threads;
    int n = 0, ok = 0;
    char err[RG_ERRLEN];
    rg_env *env;
    float obs[64];
    if (rg_env_create(m, &env, err, sizeof err))
        return -1;
    for (int j = 0;; j++) {
        uint64_t seed;
        double altitude;
        if (rg_policy_schedule_record(sched, j, &seed, &altitude))
            break;
        rg_info info;
        uint8_t te = 0, tr = 0;
        rg_env_reset(env, seed, obs, &info);
        rg_action action;
        for (int32_t k = 0; !te && !tr; k++) {
            rg_policy_act(sched, obs, seed, k, &action);
            rg_env_step(env, &action, obs, NULL, &te, &tr, &info);
        }
        n++;
        if (info.altitude == altitude)
            ok++;
        else
            fprintf(stderr, "evaluate: %s: schedules[%d] (seed %" PRIu64 "): replayed altitude %.17g, recorded %.17g\n",
                    path, j, seed, info.altitude, altitude);
    }
    rg_env_free(env);
    *total = n;
    return ok;
}

/* Loads the policy of --policy or --baseline into *p, in *m (NULL: the policy's embedded config,
 * or builtin:takeoff for a baseline; loaded here then). Returns 0 or the exit status. */
static int open_policy(const settings *a, rg_model **m, rg_policy **p)
{
    char err[RG_ERRLEN];
    int rc;
    if (a->policy) {
        if ((!*m && (rc = rg_policy_config(a->policy, m, err, sizeof err))) || // the policy's embedded config
            (rc = rg_policy_load(a->policy, *m, p, err, sizeof err))) {
            cli_error(TOOL, "%s", err);
            return rc == RG_ENOMEM ? RG_EXIT_FAIL : RG_EXIT_USAGE;
        }
        return RG_EXIT_OK;
    }
    if (!*m && !(*m = cli_model(TOOL, NULL, "takeoff")))
        return RG_EXIT_USAGE;
    if (rg_policy_baseline(*m, a->baseline, p, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return RG_EXIT_USAGE;
    }
    return RG_EXIT_OK;
}

/* Evaluates p and prints its JSON object then json_end, or its table (of form, may be NULL): the
 * policy, the baselines beside a --policy, the bound and the ceiling. Returns the exit status. */
static int score(const settings *a, const rg_policy *p, const task_form *form, const char *json_end)
{
    const rg_model *mm = rg_policy_model(p);
    const int root = mpi.comm.rank == 0, episodes = (int)a->episodes, threads = (int)a->threads;
    rg_info *infos = a->json ? NULL : malloc((size_t)episodes * sizeof *infos); // the bound's and ceiling's
    if (!a->json && !infos) {
        cli_error(TOOL, "%s", rg_strerror(RG_ENOMEM));
        return RG_EXIT_FAIL;
    }
    rg_eval_stats st;
    int rc = eval_stats(p, mm, episodes, a->seed, threads, &st, infos), status = RG_EXIT_OK;
    if (rc) {
        cli_error(TOOL, "evaluation failed: %s", rg_strerror(rc));
        status = rc == RG_EMISMATCH ? RG_EXIT_USAGE : RG_EXIT_FAIL;
    } else if (a->json) {
        if (root)
            print_json(&st, json_end);
    } else {
        if (root) {
            print_header(form, episodes, a->seed);
            print_row(rg_policy_kind(p), &st);
        }
        if (a->policy)
            status = baselines(mm, episodes, a->seed, threads);
        if (root && status == RG_EXIT_OK)
            print_references(infos, episodes);
    }
    free(infos);
    return status;
}

/* The columns of --list-tasks, in order: the table's header, the JSON key, the rung's field. */
static const struct {
    const char *header, *key;
    size_t field;
} task_columns[] = {
    {"task", "name", offsetof(rg_rung, name)},
    {"config", "config", offsetof(rg_rung, config)},
    {"Gymnasium id", "id", offsetof(rg_rung, gym_id)},
    {"continuous", "continuous", offsetof(rg_rung, continuous)},
    {"continuous id", "continuous_id", offsetof(rg_rung, continuous_id)},
    {"summary", "summary", offsetof(rg_rung, summary)},
};
enum { TASK_COLUMNS = sizeof task_columns / sizeof task_columns[0] };

/* Column c of rung r, or NULL where the rung has none (a rung without a continuous form). */
static const char *task_cell(const rg_rung *r, int c)
{
    return *(const char *const *)(const void *)((const char *)r + task_columns[c].field);
}

/* A cell of --list-tasks' table: padded to width, the last one of its line ending it. */
static void print_cell(const char *v, int width, int last)
{
    if (last)
        printf("%s\n", v);
    else
        printf("%-*s ", width, v);
}

/* --list-tasks: the ladder as a table (columns as wide as their widest cell, "-" for none), or
 * with --json as an array of objects (null for none). */
static void list_tasks(int json)
{
    const rg_rung *r;
    int width[TASK_COLUMNS];
    for (int c = 0; c < TASK_COLUMNS; c++) {
        width[c] = (int)strlen(task_columns[c].header);
        for (int i = 0; (r = rg_ladder_rung(i)); i++)
            if (task_cell(r, c) && (int)strlen(task_cell(r, c)) > width[c])
                width[c] = (int)strlen(task_cell(r, c));
    }
    for (int c = 0; !json && c < TASK_COLUMNS; c++)
        print_cell(task_columns[c].header, width[c], c + 1 == TASK_COLUMNS);
    for (int i = 0; (r = rg_ladder_rung(i)); i++) {
        for (int c = 0; c < TASK_COLUMNS; c++) {
            const char *v = task_cell(r, c);
            if (!json) {
                print_cell(v ? v : "-", width[c], c + 1 == TASK_COLUMNS);
                continue;
            }
            printf("%s\"%s\": ", c ? ", " : i ? ", {" : "[{", task_columns[c].key);
            if (v)
                cli_json_string(v);
            else
                printf("null");
        }
        if (json)
            printf("}");
    }
    if (json)
        printf("%s]\n", rg_ladder_rung(0) ? "" : "[");
}

/* A task --tasks scores, its model and the policy in it. */
typedef struct task {
    task_form form;
    rg_model *m;
    rg_policy *p;
} task;

/* The ladder's continuous forms are builtins: their name is their config's without the prefix. */
static const char builtin_prefix[] = "builtin:";

/* Sets *f to rung r's task (continuous: its continuous form's); returns 0 when it has none. */
static int task_of(const rg_rung *r, int continuous, task_form *f)
{
    if (!continuous) {
        *f = (task_form){r->name, r->config, r->gym_id};
        return 1;
    }
    if (!r->continuous || strncmp(r->continuous, builtin_prefix, sizeof builtin_prefix - 1) != 0)
        return 0;
    *f = (task_form){r->continuous + sizeof builtin_prefix - 1, r->continuous, r->continuous_id};
    return 1;
}

/* Sets the tasks of t (room for every rung of the ladder and its continuous form) to those list
 * names ("all": every rung; "continuous": every rung's continuous form; or names joined by commas,
 * each a rung's or a continuous form's, each once), in its order; returns their count, or -1 after
 * saying what is wrong. */
static int parse_tasks(const char *list, task *t)
{
    int n = 0;
    const rg_rung *r;
    const int every_form = strcmp(list, "continuous") == 0;
    if (every_form || strcmp(list, "all") == 0) {
        for (int i = 0; (r = rg_ladder_rung(i)); i++)
            n += task_of(r, every_form, &t[n].form);
        return n;
    }
    for (const char *s = list;; s++) {
        const size_t len = strcspn(s, ",");
        task_form f = {NULL, NULL, NULL};
        for (int i = 0; !f.name && (r = rg_ladder_rung(i)); i++)
            for (int continuous = 0; continuous < 2; continuous++) {
                task_form g;
                if (task_of(r, continuous, &g) && strlen(g.name) == len && strncmp(g.name, s, len) == 0)
                    f = g;
            }
        if (!f.name) {
            cli_error(TOOL, "--tasks: no task '%.*s' (evaluate --list-tasks lists them, or all, or continuous)",
                      (int)len, s);
            return -1;
        }
        for (int k = 0; k < n; k++)
            if (strcmp(t[k].form.name, f.name) == 0) {
                cli_error(TOOL, "--tasks: %s is named twice", f.name);
                return -1;
            }
        t[n++].form = f;
        s += len;
        if (!*s)
            return n;
    }
}

/* --tasks: scores --policy or --baseline on each task of the list, every task's policy loaded
 * before any output (a policy that does not fit one task prints nothing). Returns the exit status. */
static int score_tasks(const settings *a)
{
    static const char *const alone[] = {"config", "schedule", "trajectory-out", "video"};
    const char *const given[] = {a->config, a->schedule, a->traj, a->video};
    for (size_t k = 0; k < sizeof alone / sizeof alone[0]; k++)
        if (given[k]) {
            cli_error(TOOL, "--tasks takes each task's config from the ladder: not with --%s", alone[k]);
            return RG_EXIT_USAGE;
        }
    int count = 0;
    while (rg_ladder_rung(count))
        count++;
    count *= 2; // each rung and its continuous form
    task *t = calloc((size_t)count + 1, sizeof *t);
    if (!t) {
        cli_error(TOOL, "%s", rg_strerror(RG_ENOMEM));
        return RG_EXIT_FAIL;
    }
    const int n = parse_tasks(a->tasks, t), root = mpi.comm.rank == 0;
    int status = n < 0 ? RG_EXIT_USAGE : RG_EXIT_OK;
    for (int i = 0; i < n && status == RG_EXIT_OK; i++)
        status = (t[i].m = cli_model(TOOL, t[i].form.config, NULL)) ? open_policy(a, &t[i].m, &t[i].p) : RG_EXIT_USAGE;
    for (int i = 0; i < n && status == RG_EXIT_OK; i++) {
        if (root && a->json) {
            printf("%s", i ? ", " : "{");
            cli_json_string(t[i].form.name);
            printf(": ");
        } else if (root && i) {
            printf("\n");
        }
        status = score(a, t[i].p, &t[i].form, i + 1 < n ? "" : "}\n");
    }
    for (int i = 0; i < count; i++) {
        rg_policy_free(t[i].p);
        rg_model_free(t[i].m);
    }
    free(t);
    return status;
}

static int run(void *settings_, const cli_run *r)
{
    const settings *a = settings_;
    const char *schedule_path = a->schedule, *config = a->config, *traj = a->traj, *video = a->video;
    const long episodes = a->episodes, threads = a->threads, video_size = a->video_size;
    const uint64_t seed = a->seed;
    const int json = a->json;
    int argc = r->argc;
    char **argv = r->argv;
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    rg_policy *p = NULL, *closed = NULL;
    int status = RG_EXIT_USAGE, rc;
    cli_mpi_none(&mpi);
    if (a->mpi && cli_mpi_start(TOOL, &argc, &argv, &mpi))
        return RG_EXIT_USAGE;
    const int root = mpi.comm.rank == 0;
    if (a->list_tasks) {
        if (root)
            list_tasks(json);
        return cli_mpi_exit(&mpi, RG_EXIT_OK);
    }
    if (a->tasks)
        return cli_mpi_exit(&mpi, score_tasks(a));
    if (video && root && video_check(TOOL, video)) // an unwritable --video is refused before any work
        return cli_mpi_exit(&mpi, RG_EXIT_USAGE);
    // An unwritable --trajectory-out is refused before any work; the file opened here is the one
    // written at the end (opened once: a FIFO's reader sees one stream).
    rg_ofile *traj_f = NULL;
    int traj_slot = -1;
    if (traj && root && cli_ofile_open(traj, -1, &traj_f, &traj_slot, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return cli_mpi_exit(&mpi, RG_EXIT_USAGE);
    }
    if (config && !(m = cli_model(TOOL, config, "takeoff"))) {
        rg_ofile_abort(traj_f);
        return cli_mpi_exit(&mpi, RG_EXIT_USAGE);
    }
    if (schedule_path) {
        if (!m) { // the schedules' embedded config
            if ((rc = rg_schedules_config(schedule_path, &m, err, sizeof err))) {
                cli_error(TOOL, "%s", err);
                goto done;
            }
        }
        if ((rc = rg_policy_schedules(schedule_path, m, &p, err, sizeof err))) {
            cli_error(TOOL, "%s", err);
            status = rc == RG_ENOMEM ? RG_EXIT_FAIL : RG_EXIT_USAGE;
            goto done;
        }
    } else if ((status = open_policy(a, &m, &p))) {
        goto done;
    }
    const rg_model *mm = rg_policy_model(p);
    if (video && root && (status = video_fits(TOOL, mm, (int)video_size))) // before any work
        goto done;
    rg_eval_stats st;
    if (schedule_path) {
        int total = 0, ok = root ? replay(p, mm, schedule_path, (int)threads, &total) : 0;
        if (ok < 0) {
            status = RG_EXIT_FAIL;
            goto done;
        }
        if (!json && root)
            printf("replay: %d of %d recorded schedules reproduce their altitude exactly\n", ok, total);
        // Closed loop: the run's policy beside the schedules, else the PD law.
        char beside[4096];
        const char *slash = strrchr(schedule_path, '/');
        int blen = snprintf(beside, sizeof beside, "%.*spolicy.json", slash ? (int)(slash - schedule_path + 1) : 0,
                            schedule_path);
        struct stat sb; // a path too long to hold is no policy beside (never a truncated name)
        if (blen < 0 || (size_t)blen >= sizeof beside || stat(beside, &sb) != 0 ||
            rg_policy_load(beside, mm, &closed, err, sizeof err))
            rg_policy_baseline(mm, "pd", &closed, NULL, 0);
        if ((rc = eval_stats(p, mm, (int)episodes, seed, (int)threads, &st, NULL))) {
            cli_error(TOOL, "evaluation failed: %s", rg_strerror(rc));
            status = RG_EXIT_FAIL;
            goto done;
        }
        rg_eval_stats cs;
        if ((rc = eval_stats(closed, mm, (int)episodes, seed, (int)threads, &cs, NULL))) {
            cli_error(TOOL, "evaluation failed: %s", rg_strerror(rc));
            status = RG_EXIT_FAIL;
            goto done;
        }
        if (json && root) {
            print_json(&st, "\n");
        } else if (root) {
            print_header(NULL, (int)episodes, seed);
            print_row("open-loop", &st);
            print_row(rg_policy_kind(closed), &cs);
        }
        status = ok == total ? RG_EXIT_OK : RG_EXIT_FAIL;
    } else if ((status = score(a, p, NULL, "\n"))) {
        goto done;
    }
    if (traj_f && status == RG_EXIT_OK) {
        status = write_trajectory(p, mm, seed, traj_f, traj);
        cli_temp_drop(traj_slot);
        traj_f = NULL; // committed or aborted there
    }
    if (video && status == RG_EXIT_OK && root) { // the episode --trajectory-out writes, or with
        uint64_t key = rg_eval_seed(seed, 0);    // --schedule the first recorded flight itself
        double recorded;
        if (schedule_path)
            rg_policy_schedule_record(p, 0, &key, &recorded);
        status = video_episode(TOOL, p, mm, key, video, (int)video_size, NULL);
    }
done:
    rg_ofile_abort(traj_f);
    rg_policy_free(p);
    rg_policy_free(closed);
    rg_model_free(m);
    return cli_mpi_exit(&mpi, status);
}

static const settings defaults = {.episodes = 1000, .threads = 1, .video_size = VIDEO_DEFAULT_SIZE};

static const cli_tool tool = {
    TOOL,
    "Usage: evaluate (--policy FILE | --schedule FILE | --baseline NAME) [--config FILE]\n"
    "                [--episodes N] [--seed S] [--threads T] [--json] [--trajectory-out FILE]\n"
    "                [--video FILE] [--video-size N] [--mpi]\n"
    "       evaluate (--policy FILE | --baseline NAME) --tasks all|continuous|NAME,... [--episodes N] [--seed S]\n"
    "                [--threads T] [--json] [--mpi]\n"
    "       evaluate --list-tasks [--json]\n"
    "Score a policy on held-out episodes: mean +- std return, mean max altitude, success rate,\n"
    "and the fraction of the bound (mean return / mean bound, bound = 1/2 (F/m - g) T^2).\n",
    options,
    sizeof options / sizeof options[0],
    NULL,
    "internal failure or a replay that does not reproduce",
    NULL,
    &defaults,
    sizeof defaults,
    run,
};

int main(int argc, char **argv) { return cli_main(&tool, argc, argv); }

/* simulate: fly the model's nominal rocket under a firing schedule; CSV and JSON out. */
#include <inttypes.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_opts.h"
#include "cli_signal.h"
#include "io.h"
#include "masks.h"
#include "rocketgym/rocketgym.h"
#include "situation.h"

static const char *const TOOL = "simulate";

typedef struct writer {
    rg_ofile *f;
    const rg_model *m;
} writer;

static int write_row(void *user, double t, const double s[RG_NSTATE], const double ds[RG_NSTATE], uint32_t mask)
{
    writer *w = user;
    char names[RG_MAX_ENGINES * (RG_MAX_NAME + 1) + 8];
    rg_mask_names(w->m, mask, names, sizeof names);
    rg_ofile_printf(w->f, "%.10g", t);
    for (int j = 0; j < RG_NSTATE; j++)
        rg_ofile_printf(w->f, ",%.12g", s[j]);
    for (int j = RG_VX; j <= RG_VZ; j++)
        rg_ofile_printf(w->f, ",%.12g", ds[j]);
    for (int j = RG_DPSI; j <= RG_DPHI; j++)
        rg_ofile_printf(w->f, ",%.12g", ds[j]);
    return rg_ofile_printf(w->f, ",%s\n", names) ? RG_EIO : 0;
}

/* The settings, as the options leave them. */
typedef struct settings {
    const char *config, *engines, *schedule, *out, *integrator;
    long situation, substeps;
    double duration, dt;
    int json;
} settings;

#define OFF(f) offsetof(settings, f)
static const cli_option options[] = {
    {"config", "FILE", CLI_TEXT, OFF(config), 0, 0, "builtin:paper", "config JSON, or builtin:NAME", 0, NULL},
    {"situation", "N", CLI_LONG, OFF(situation), 1, 4, "",
     "fire the engines of the paper's Table I: 1 M1D+T1+T2, 2 M1D, 3 M1D+T1, 4 M1D+T2", CLI_ONE_OF, NULL},
    {"engines", "LIST", CLI_TEXT, OFF(engines), 0, 0, NULL,
     "fire these engines throughout (NAME,NAME...; always-on engines fire anyway)", CLI_ONE_OF, NULL},
    {"schedule", "FILE", CLI_TEXT, OFF(schedule), 0, 0, NULL,
     "fire what the schedule says: {\"segments\": [{\"t\": 0.0, \"engines\": [\"M1D\", \"T1\"]}, ...]}", CLI_ONE_OF,
     NULL},
    {"duration", "S", CLI_REAL, OFF(duration), 0, 1e6, "the config's sim.duration", "flight length in s", 0, NULL},
    {"dt", "S", CLI_REAL, OFF(dt), 1e-9, 1e3, "sim.dt", "step in s, one CSV row per step", 0, NULL},
    {"integrator", "NAME", CLI_TEXT, OFF(integrator), 0, 0, "sim.integrator", "euler or rk4", 0, NULL},
    {"substeps", "N", CLI_LONG, OFF(substeps), 1, 1000, "sim.substeps", "integrator steps per step", 0, NULL},
    {"out", "FILE", CLI_TEXT, OFF(out), 0, 0, NULL, "write the trajectory as CSV (gzipped when FILE ends in .gz)", 0,
     NULL},
    {"json", NULL, CLI_FLAG, OFF(json), 0, 0, NULL,
     "print {\"steps\", \"max_altitude\", \"failure\", \"end_time\", \"final_state\"} as JSON", 0, NULL},
};

static void epilog(FILE *f)
{
    fprintf(f, "CSV columns: t,x,y,z,vx,vy,vz,psi,theta,phi,dpsi,dtheta,dphi,ax,ay,az,ddpsi,ddtheta,ddphi,engines\n"
               "(SI units, angles in rad; a* and dd* are the derivatives at that row; engines is A+B).\n"
               "A flight ends early at a failure: gimbal_lock (pitch at +-90 deg), crash (back on the pad),\n"
               "nonfinite. The rows up to it are written and the failure is reported.\n");
}

static int run(void *settings_, const cli_run *cr)
{
    (void)cr;
    const settings *a = settings_;
    rg_model *m = cli_model(TOOL, a->config, "paper");
    if (!m)
        return RG_EXIT_USAGE;
    int status = RG_EXIT_USAGE;
    char err[RG_ERRLEN];
    rg_schedule sched = {0, NULL, NULL};
    rg_params p;
    rg_sim_opts o;
    rg_task task;
    rg_model_nominal(m, &p, &task);
    rg_sim_opts_from_model(m, &task, &o);
    if (a->duration >= 0)
        o.duration = a->duration;
    if (a->dt > 0)
        o.dt = a->dt;
    if (a->substeps > 0)
        o.substeps = (int)a->substeps;
    if (a->integrator) {
        if (strcmp(a->integrator, "euler") == 0)
            o.integrator = RG_EULER;
        else if (strcmp(a->integrator, "rk4") == 0)
            o.integrator = RG_RK4;
        else {
            cli_error(TOOL, "--integrator: '%s' is not euler or rk4", a->integrator);
            goto done;
        }
    }
    if (o.duration / o.dt > 1e7) {
        cli_error(TOOL, "%g s at dt %g is over the limit of 10^7 steps", o.duration, o.dt);
        goto done;
    }
    uint32_t mask;
    if (a->schedule) {
        if (rg_schedule_load(a->schedule, m, &sched, err, sizeof err)) {
            cli_error(TOOL, "%s", err);
            goto done;
        }
    } else {
        int rc = a->situation ? rg_situation_mask(m, (int)a->situation, &mask, err, sizeof err)
                              : rg_engine_list_mask(m, a->engines, &mask, err, sizeof err);
        if (rc) {
            cli_error(TOOL, "%s", err);
            goto done;
        }
        if (rg_schedule_constant(&sched, mask)) {
            cli_error(TOOL, "out of memory");
            status = RG_EXIT_FAIL;
            goto done;
        }
    }
    writer w = {NULL, m};
    int slot = -1;
    if (a->out) {
        if (cli_ofile_open(a->out, -1, &w.f, &slot, err, sizeof err)) {
            cli_error(TOOL, "%s", err);
            goto done;
        }
        rg_ofile_printf(w.f, "t");
        for (int j = 0; j < RG_NSTATE; j++)
            rg_ofile_printf(w.f, ",%s", rg_state_name(j));
        rg_ofile_printf(w.f, ",ax,ay,az,ddpsi,ddtheta,ddphi,engines\n");
    }
    rg_sim_result r;
    int rc = rg_simulate(&p, &o, &sched, w.f ? write_row : NULL, &w, &r);
    if (rc) {
        status = cli_write_failed(TOOL, w.f, rc, "simulation");
        goto done;
    }
    if (w.f && cli_ofile_commit(w.f, slot, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        status = RG_EXIT_FAIL;
        goto done;
    }
    if (r.failure != RG_FAILURE_NONE)
        fprintf(stderr, "simulate: note: the flight ended at t = %g s: %s\n", r.end_time,
                r.failure == RG_FAILURE_GIMBAL
                    ? "gimbal_lock (pitch reached +-90 deg, where the Euler-angle equations are singular)"
                : r.failure == RG_FAILURE_CRASH ? "crash (fell back onto the pad)"
                                                : "nonfinite (the state stopped being finite)");
    if (a->json) {
        printf("{\"steps\": %" PRId64 ", \"max_altitude\": ", r.steps);
        cli_json_number(r.max_altitude);
        printf(", \"failure\": \"%s\", \"end_time\": ", rg_failure_name(r.failure));
        cli_json_number(r.end_time);
        printf(", \"final_state\": {");
        for (int j = 0; j < RG_NSTATE; j++) {
            printf("%s\"%s\": ", j ? ", " : "", rg_state_name(j));
            cli_json_number(r.final_state[j]);
        }
        printf("}}\n");
    } else if (!a->out) {
        printf("steps %" PRId64 ", max altitude %.6g m, ended (%s) at t = %g s\n", r.steps, r.max_altitude,
               rg_failure_name(r.failure), r.end_time);
        for (int j = 0; j < RG_NSTATE; j++)
            printf("  %-7s % .10g\n", rg_state_name(j), r.final_state[j]);
    }
    status = RG_EXIT_OK;
done:
    rg_schedule_free(&sched);
    rg_model_free(m);
    return status;
}

static const settings defaults = {.duration = -1, .dt = -1};

static const cli_tool tool = {
    TOOL,
    "Usage: simulate [--config FILE] (--situation 1..4 | --engines NAME,NAME... | --schedule FILE)\n"
    "                [--duration S] [--dt S] [--integrator euler|rk4] [--substeps N]\n"
    "                [--out FILE] [--json]\n"
    "Fly the config's nominal rocket (each distribution at its mode, mean or first choice).\n",
    options,
    sizeof options / sizeof options[0],
    epilog,
    "internal failure (I/O)",
    NULL,
    &defaults,
    sizeof defaults,
    run,
};

int main(int argc, char **argv) { return cli_main(&tool, argc, argv); }

/* simulate: fly the model's nominal rocket under a firing schedule; CSV and JSON out. */
#include <getopt.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "io.h"
#include "masks.h"
#include "rocketgym/rocketgym.h"
#include "situation.h"

static const char *const TOOL = "simulate";

static void usage(FILE *f)
{
    fprintf(f, "Usage: simulate [--config FILE] (--situation 1..4 | --engines NAME,NAME... | --schedule FILE)\n"
               "                [--duration S] [--dt S] [--integrator euler|rk4] [--substeps N]\n"
               "                [--out FILE] [--json]\n"
               "Fly the config's nominal rocket (each distribution at its mode, mean or first choice).\n\n"
               "  --config FILE        config JSON, or builtin:NAME (default builtin:paper)\n"
               "  --situation N        the paper's Table I: 1 M1D+T1+T2, 2 M1D, 3 M1D+T1, 4 M1D+T2\n"
               "  --engines LIST       fire these engines throughout (always-on engines fire anyway)\n"
               "  --schedule FILE      {\"segments\": [{\"t\": 0.0, \"engines\": [\"M1D\", \"T1\"]}, ...]}\n"
               "  --duration S         flight length in s (default: the config's sim.duration)\n"
               "  --dt S               step in s, one CSV row per step (default: sim.dt)\n"
               "  --integrator NAME    euler or rk4 (default: sim.integrator)\n"
               "  --substeps N         integrator steps per step (default: sim.substeps)\n"
               "  --out FILE           write the trajectory as CSV (gzipped when FILE ends in .gz)\n"
               "  --json               print {\"steps\", \"max_altitude\", \"failure\", \"final_state\"} as JSON\n"
               "  --help, --version\n\n"
               "CSV columns: t,x,y,z,vx,vy,vz,psi,theta,phi,dpsi,dtheta,dphi,ax,ay,az,ddpsi,ddtheta,ddphi,engines\n"
               "(SI units, angles in rad; a* and dd* are the derivatives at that row; engines is A+B).\n"
               "A flight ends early at a failure: gimbal_lock (pitch at +-90 deg), crash (back on the pad),\n"
               "nonfinite. The rows up to it are written and the failure is reported.\n"
               "Exit status: 0 success, 1 internal failure (I/O), 2 bad input or usage.\n");
}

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

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"config", required_argument, 0, 'c'},
                                         {"situation", required_argument, 0, 's'},
                                         {"engines", required_argument, 0, 'e'},
                                         {"schedule", required_argument, 0, 'S'},
                                         {"duration", required_argument, 0, 'd'},
                                         {"dt", required_argument, 0, 't'},
                                         {"integrator", required_argument, 0, 'i'},
                                         {"substeps", required_argument, 0, 'n'},
                                         {"out", required_argument, 0, 'o'},
                                         {"json", no_argument, 0, 'j'},
                                         {"help", no_argument, 0, 'h'},
                                         {"version", no_argument, 0, 'V'},
                                         {0, 0, 0, 0}};
    const char *config = NULL, *engines = NULL, *schedule_path = NULL, *out = NULL, *integ = NULL;
    long situation = 0, substeps = 0;
    double duration = -1, dt = -1;
    int json = 0, sources = 0, c;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        switch (c) {
        case 'c': config = optarg; break;
        case 's':
            if (cli_long(TOOL, "--situation", optarg, 1, 4, &situation))
                return cli_usage_error(TOOL);
            sources++;
            break;
        case 'e': engines = optarg, sources++; break;
        case 'S': schedule_path = optarg, sources++; break;
        case 'd':
            if (cli_double(TOOL, "--duration", optarg, 0, 1e6, &duration))
                return cli_usage_error(TOOL);
            break;
        case 't':
            if (cli_double(TOOL, "--dt", optarg, 1e-9, 1e3, &dt))
                return cli_usage_error(TOOL);
            break;
        case 'i': integ = optarg; break;
        case 'n':
            if (cli_long(TOOL, "--substeps", optarg, 1, 1000, &substeps))
                return cli_usage_error(TOOL);
            break;
        case 'o': out = optarg; break;
        case 'j': json = 1; break;
        case 'h': usage(stdout); return RG_EXIT_OK;
        case 'V': printf("simulate (rocketgym) %s\n", rg_version()); return RG_EXIT_OK;
        default: return cli_bad_option(TOOL, argv);
        }
    }
    if (cli_no_operands(TOOL, argc, argv))
        return RG_EXIT_USAGE;
    if (sources != 1) {
        cli_error(TOOL, "give exactly one of --situation, --engines, --schedule");
        return cli_usage_error(TOOL);
    }
    rg_model *m = cli_model(TOOL, config, "paper");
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
    if (duration >= 0)
        o.duration = duration;
    if (dt > 0)
        o.dt = dt;
    if (substeps > 0)
        o.substeps = (int)substeps;
    if (integ) {
        if (strcmp(integ, "euler") == 0)
            o.integrator = RG_EULER;
        else if (strcmp(integ, "rk4") == 0)
            o.integrator = RG_RK4;
        else {
            cli_error(TOOL, "--integrator: '%s' is not euler or rk4", integ);
            goto done;
        }
    }
    if (o.duration / o.dt > 1e7) {
        cli_error(TOOL, "%g s at dt %g is over the limit of 10^7 steps", o.duration, o.dt);
        goto done;
    }
    uint32_t mask;
    if (schedule_path) {
        if (rg_schedule_load(schedule_path, m, &sched, err, sizeof err)) {
            cli_error(TOOL, "%s", err);
            goto done;
        }
    } else {
        int rc = situation ? rg_situation_mask(m, (int)situation, &mask, err, sizeof err)
                           : rg_engine_list_mask(m, engines, &mask, err, sizeof err);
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
    if (out) {
        if (rg_ofile_open(out, -1, &w.f, err, sizeof err)) {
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
    if (w.f && rg_ofile_commit(w.f, err, sizeof err)) {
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
    if (json) {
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
    } else if (!out) {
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

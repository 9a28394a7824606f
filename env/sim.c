#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rhs.h"
#include "rocketgym/error.h"
#include "rocketgym/sim.h"
#include "sim_internal.h"

void rg_sim_opts_from_model(const rg_model *m, const rg_task *task, rg_sim_opts *opts)
{
    opts->dt = rg_model_dt(m);
    opts->duration = task->duration;
    opts->integrator = rg_model_integrator(m);
    opts->substeps = rg_model_substeps(m);
    opts->ground = rg_model_ground(m);
}

static int all_finite(const double *s)
{
    for (int j = 0; j < RG_NSTATE; j++)
        if (!isfinite(s[j]))
            return 0;
    return 1;
}

int rg_simulate(const rg_params *p, const rg_sim_opts *o, const rg_schedule *schedule, rg_row_fn row, void *user,
                rg_sim_result *out)
{
    if (!p || !out || !rg_sim_opts_ok(o))
        return RG_EINVAL;
    rg_coef c;
    rg_coef_init(&c, p);
    double air[AIR_N];
    const double *a = rg_params_air(p) ? air : NULL;
    if (a)
        rg_air_rows(p, air);
    int64_t n = (int64_t)lround(o->duration / o->dt);
    double s[RG_NSTATE], prev[RG_NSTATE], ds[RG_NSTATE], F[3], M[3];
    double h = o->dt / o->substeps;
    memcpy(s, p->initial, sizeof s);
    int lifted = !o->ground || s[RG_X] > 0;
    double c0, s0;
    rg_sincos(s[RG_THETA], &s0, &c0);
    memset(out, 0, sizeof *out);
    out->max_altitude = s[RG_X];
    for (int64_t k = 0;; k++) {
        uint32_t mask = (schedule ? rg_schedule_mask_at(schedule, k, o->dt) : 0) | p->always_on;
        rg_wrench(p, mask, F, M);
        rg_rhs(&c, F, M, s, ds, a);
        if (!all_finite(ds)) { // a finite state whose derivative overflows: stop before writing it
            out->failure = RG_FAILURE_NONFINITE;
            out->end_time = (double)k * o->dt;
            break;
        }
        if (row) {
            int rc = row(user, (double)k * o->dt, s, ds, mask);
            if (rc) {
                memcpy(out->final_state, s, sizeof s);
                return rc;
            }
        }
        if (s[RG_X] > out->max_altitude)
            out->max_altitude = s[RG_X];
        out->end_time = (double)k * o->dt;
        if (k == n || out->failure)
            break;
        memcpy(prev, s, sizeof s);
        for (int j = 0; j < o->substeps && !out->failure; j++) {
            double before[RG_NSTATE];
            memcpy(before, s, sizeof s);
            if (o->integrator == RG_EULER)
                rg_euler_step(&c, F, M, h, s, a);
            else
                rg_rk4_step(&c, F, M, h, s, a);
            if (o->ground && rg_pad_apply(s, before, &lifted))
                out->failure = RG_FAILURE_CRASH;
        }
        if (!all_finite(s)) {
            memcpy(s, prev, sizeof s);
            out->failure = RG_FAILURE_NONFINITE;
            out->end_time = (double)(k + 1) * o->dt;
            break;
        }
        out->steps++;
        double s1, c1;
        rg_sincos(s[RG_THETA], &s1, &c1);
        if (rg_gimbal_lock(s, c0, c1))
            out->failure = out->failure ? out->failure : RG_FAILURE_GIMBAL;
        c0 = c1;
    }
    memcpy(out->final_state, s, sizeof s);
    return RG_OK;
}

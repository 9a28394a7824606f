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
        rg_rhs(&c, F, M, s, ds);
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
                rg_euler_step(&c, F, M, h, s);
            else
                rg_rk4_step(&c, F, M, h, s);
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

int rg_situation_mask(const rg_model *m, int n, uint32_t *mask, char *err, size_t errlen)
{
    static const char *const table[4][3] = {
        {"M1D", "T1", "T2"}, {"M1D", NULL, NULL}, {"M1D", "T1", NULL}, {"M1D", "T2", NULL}};
    if (n < 1 || n > 4) {
        if (err && errlen)
            snprintf(err, errlen, "situation %d: must be 1 to 4 (Table I)", n);
        return RG_EINVAL;
    }
    *mask = 0;
    for (int i = 0; i < 3 && table[n - 1][i]; i++) {
        int e = rg_model_engine_index(m, table[n - 1][i]);
        if (e < 0) {
            if (err && errlen)
                snprintf(err, errlen, "%s: situation %d needs an engine named %s", rg_model_label(m), n,
                         table[n - 1][i]);
            return RG_EINVAL;
        }
        *mask |= 1u << e;
    }
    return RG_OK;
}

int rg_engine_list_mask(const rg_model *m, const char *list, uint32_t *mask, char *err, size_t errlen)
{
    *mask = 0;
    const char *p = list;
    while (p && *p) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        char name[RG_MAX_NAME + 2];
        int e = -1;
        if (len > 0 && len <= RG_MAX_NAME) {
            memcpy(name, p, len);
            name[len] = '\0';
            e = rg_model_engine_index(m, name);
        }
        if (e < 0) {
            if (err && errlen)
                snprintf(err, errlen, "%s: no engine named '%.*s'", rg_model_label(m), (int)(len > 64 ? 64 : len), p);
            return RG_EINVAL;
        }
        *mask |= 1u << e;
        p = end ? end + 1 : NULL;
    }
    return RG_OK;
}

void rg_mask_names(const rg_model *m, uint32_t mask, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < rg_model_engine_count(m); i++) {
        if (!((mask >> i) & 1u))
            continue;
        int w = snprintf(buf + used, len - used, "%s%s", used ? "+" : "", rg_model_engine_name(m, i));
        if (w < 0 || (size_t)w >= len - used)
            break;
        used += (size_t)w;
    }
    if (!used)
        snprintf(buf, len, "none");
}

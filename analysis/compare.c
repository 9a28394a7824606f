/* The paper's comparison model (Figure 11): nonlinear and linear flights side by side. */
#include <math.h>
#include <string.h>

#include "rocketgym/analysis.h"
#include "rocketgym/error.h"

typedef struct lin_flight {
    const rg_linear *lin;
    double c[RG_NSTATE];  // B du + f0: the constant input of the linear model
    double dx[RG_NSTATE]; // x - x0
    double h;             // integrator step (s)
    int substeps;
    int integrator;
    rg_compare_fn row;
    void *user;
} lin_flight;

/* k = A dx + c */
static void lin_rhs(const lin_flight *f, const double *dx, double *k)
{
    for (int r = 0; r < RG_NSTATE; r++) {
        double acc = f->c[r];
        for (int j = 0; j < RG_NSTATE; j++)
            acc += f->lin->A[r][j] * dx[j];
        k[r] = acc;
    }
}

static void lin_step(lin_flight *f)
{
    double k[RG_NSTATE], acc[RG_NSTATE], tmp[RG_NSTATE];
    double h = f->h;
    for (int sub = 0; sub < f->substeps; sub++) {
        if (f->integrator == RG_EULER) {
            lin_rhs(f, f->dx, k);
            for (int j = 0; j < RG_NSTATE; j++)
                f->dx[j] += h * k[j];
            continue;
        }
        lin_rhs(f, f->dx, k);
        for (int j = 0; j < RG_NSTATE; j++) {
            acc[j] = k[j];
            tmp[j] = f->dx[j] + 0.5 * h * k[j];
        }
        lin_rhs(f, tmp, k);
        for (int j = 0; j < RG_NSTATE; j++) {
            acc[j] += 2.0 * k[j];
            tmp[j] = f->dx[j] + 0.5 * h * k[j];
        }
        lin_rhs(f, tmp, k);
        for (int j = 0; j < RG_NSTATE; j++) {
            acc[j] += 2.0 * k[j];
            tmp[j] = f->dx[j] + h * k[j];
        }
        lin_rhs(f, tmp, k);
        for (int j = 0; j < RG_NSTATE; j++)
            f->dx[j] += h / 6.0 * (acc[j] + k[j]);
    }
}

/* Row callback of the nonlinear flight: report both states, then advance the linear model. */
static int on_row(void *user, double t, const double s[RG_NSTATE], const double ds[RG_NSTATE], uint32_t mask)
{
    lin_flight *f = user;
    double x[RG_NSTATE];
    (void)ds;
    (void)mask;
    for (int j = 0; j < RG_NSTATE; j++)
        x[j] = f->lin->x0[j] + f->dx[j];
    if (f->row) {
        int rc = f->row(f->user, t, s, x);
        if (rc)
            return rc;
    }
    lin_step(f);
    return 0;
}

int rg_linear_compare(const rg_params *p, const rg_linear *lin, const double *u, const rg_sim_opts *opts,
                      rg_compare_fn row, void *user, rg_sim_result *out)
{
    if (!p || !lin || !u || !opts || !out || lin->n_inputs != p->n_engines || opts->substeps < 1)
        return RG_EINVAL;
    rg_params q = *p;
    lin_flight f;
    memset(&f, 0, sizeof f);
    f.lin = lin;
    f.h = opts->dt / opts->substeps;
    f.substeps = opts->substeps;
    f.integrator = opts->integrator;
    f.row = row;
    f.user = user;
    // The nonlinear rocket: forces u along the configured directions, only the engines of the mask.
    double du[RG_MAX_ENGINES] = {0};
    for (int i = 0; i < p->n_engines; i++) {
        const double *fo = p->force[i];
        double mag = sqrt(fo[0] * fo[0] + fo[1] * fo[1] + fo[2] * fo[2]);
        int on = (lin->mask >> i) & 1u;
        if (!isfinite(u[i]))
            return RG_EINVAL;
        for (int a = 0; a < 3; a++)
            q.force[i][a] = on && mag > 0 ? fo[a] / mag * u[i] : 0.0;
        du[i] = on ? u[i] - lin->u0[i] : 0.0;
    }
    q.always_on = lin->mask;
    memcpy(q.initial, lin->x0, sizeof q.initial);
    for (int r = 0; r < RG_NSTATE; r++) {
        double acc = lin->f0[r];
        for (int i = 0; i < p->n_engines; i++)
            acc += lin->B[r][i] * du[i];
        f.c[r] = acc;
    }
    rg_sim_opts o = *opts;
    o.ground = 0;
    return rg_simulate(&q, &o, NULL, on_row, &f, out);
}

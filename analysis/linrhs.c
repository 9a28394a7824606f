#include <math.h>

#include "lin_internal.h"
#include "rocketgym/analysis.h"

void rg_engine_unit(const rg_params *p, int i, double d[3], double mo[3])
{
    const double *f = p->force[i], *r = p->position[i];
    double mag = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    if (!(mag > 0)) {
        d[0] = d[1] = d[2] = 0;
        mo[0] = mo[1] = mo[2] = 0;
        return;
    }
    d[0] = f[0] / mag;
    d[1] = f[1] / mag;
    d[2] = f[2] / mag;
    mo[0] = r[1] * d[2] - r[2] * d[1];
    mo[1] = r[2] * d[0] - r[0] * d[2];
    mo[2] = r[0] * d[1] - r[1] * d[0];
}

void rg_input_wrench(const rg_params *p, const double *u, double F[3], double M[3])
{
    F[0] = F[1] = F[2] = 0;
    M[0] = M[1] = M[2] = 0;
    for (int i = 0; i < p->n_engines; i++) {
        double d[3], mo[3];
        if (u[i] == 0)
            continue;
        rg_engine_unit(p, i, d, mo);
        for (int a = 0; a < 3; a++) {
            F[a] += u[i] * d[a];
            M[a] += u[i] * mo[a];
        }
    }
}

void rg_lin_rhs(const rg_params *p, const double s[RG_NSTATE], const double *u, double ds[RG_NSTATE])
{
    double F[3], M[3];
    rg_input_wrench(p, u, F, M);
    rg_derivative(p, F, M, s, ds);
}

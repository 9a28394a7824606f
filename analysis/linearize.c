/* The paper's linearization (section II.F): operating point, residual, A, B, C, D, eigenvalues. */
#include <math.h>
#include <string.h>

#include "rocketgym/analysis.h"
#include "rocketgym/error.h"

int rg_linearize(const rg_params *p, uint32_t mask, int method, rg_linear *out)
{
    if (!p || !out || p->n_engines < 1 || p->n_engines > RG_MAX_ENGINES)
        return RG_EINVAL;
    if (mask == 0 || (p->n_engines < 32 && (mask >> p->n_engines) != 0))
        return RG_EINVAL;
    memset(out, 0, sizeof *out);
    out->n_inputs = p->n_engines;
    out->mask = mask;
    out->x0[RG_X] = p->initial[RG_X];
    for (int i = 0; i < p->n_engines; i++) {
        const double *f = p->force[i];
        out->u0[i] = ((mask >> i) & 1u) ? sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) : 0.0;
    }
    rg_lin_rhs(p, out->x0, out->u0, out->f0);
    int rc = rg_jacobian(p, out->x0, out->u0, method, out->A, out->B);
    if (rc)
        return rc;
    out->C[0][RG_X] = out->C[1][RG_Y] = out->C[2][RG_Z] = 1;
    for (int j = 0; j < RG_NSTATE; j++)
        out->residual_norm = fmax(out->residual_norm, fabs(out->f0[j]));
    out->equilibrium = out->residual_norm == 0;
    if ((rc = rg_eigenvalues((const double(*)[RG_NSTATE])out->A, out->eig_re, out->eig_im)))
        return rc;
    out->max_real = -INFINITY;
    for (int j = 0; j < RG_NSTATE; j++)
        out->max_real = fmax(out->max_real, out->eig_re[j]);
    out->stable = out->max_real <= RG_STABILITY_TOL;
    return RG_OK;
}

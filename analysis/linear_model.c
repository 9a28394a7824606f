/* The paper's linearization (section II.F): operating point, residual, A, B, C, D, eigenvalues. */
#include <math.h>
#include <string.h>

#include "rocketgym/analysis.h"
#include "rocketgym/error.h"

/* |f|, without overflowing when a component's square does not fit a double. */
static double norm3(const double *f)
{
    double n = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    if (isfinite(n))
        return n;
    double s = fmax(fabs(f[0]), fmax(fabs(f[1]), fabs(f[2])));
    double a = f[0] / s, b = f[1] / s, c = f[2] / s;
    return s * sqrt(a * a + b * b + c * c);
}

static int all_finite(const double *a, int n, int stride, int cols)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < cols; j++)
            if (!isfinite(a[i * stride + j]))
                return 0;
    return 1;
}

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
        out->u0[i] = ((mask >> i) & 1u) ? norm3(f) : 0.0;
    }
    rg_lin_rhs(p, out->x0, out->u0, out->f0);
    int rc = rg_jacobian(p, out->x0, out->u0, method, out->A, out->B);
    if (rc)
        return rc;
    // A linearization with a non-finite entry means nothing (the config's numbers overflow or
    // underflow the equations): refused here rather than printed.
    if (!all_finite(out->u0, 1, 0, p->n_engines) || !all_finite(out->f0, 1, 0, RG_NSTATE) ||
        !all_finite(&out->A[0][0], RG_NSTATE, RG_NSTATE, RG_NSTATE) ||
        !all_finite(&out->B[0][0], RG_NSTATE, RG_MAX_ENGINES, p->n_engines))
        return RG_ENUMERIC;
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

/* Jacobians of the equations of motion (2a-2f, with R = Rz Ry Rx): analytic and central differences. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "lin_internal.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"

typedef double mat3[3][3];

static void mul3(const mat3 a, const mat3 b, mat3 out)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
}

/* R = a b c */
static void mul33(const mat3 a, const mat3 b, const mat3 c, mat3 out)
{
    mat3 t;
    mul3(a, b, t);
    mul3(t, c, out);
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void analytic(const rg_params *p, const double s[RG_NSTATE], const double *u, double A[RG_NSTATE][RG_NSTATE],
                     double B[RG_NSTATE][RG_MAX_ENGINES])
{
    double F[3], M[3];
    rg_input_wrench(p, u, F, M);
    double sps = sin(s[RG_PSI]), cps = cos(s[RG_PSI]);
    double sth = sin(s[RG_THETA]), cth = cos(s[RG_THETA]);
    double sph = sin(s[RG_PHI]), cph = cos(s[RG_PHI]);
    double dps = s[RG_DPSI], dth = s[RG_DTHETA], dph = s[RG_DPHI];
    double m = p->mass, it = p->inertia_t, ia = p->inertia_a;

    // Elementary rotations and their derivatives.
    const mat3 rz = {{cps, -sps, 0}, {sps, cps, 0}, {0, 0, 1}};
    const mat3 drz = {{-sps, -cps, 0}, {cps, -sps, 0}, {0, 0, 0}};
    const mat3 ry = {{cth, 0, sth}, {0, 1, 0}, {-sth, 0, cth}};
    const mat3 dry = {{-sth, 0, cth}, {0, 0, 0}, {-cth, 0, -sth}};
    const mat3 rx = {{1, 0, 0}, {0, cph, -sph}, {0, sph, cph}};
    const mat3 drx = {{0, 0, 0}, {0, -sph, -cph}, {0, cph, -sph}};
    mat3 R, Rps, Rth, Rph;
    mul33(rz, ry, rx, R);
    mul33(drz, ry, rx, Rps);
    mul33(rz, dry, rx, Rth);
    mul33(rz, ry, drx, Rph);

    memset(A, 0, sizeof(double) * RG_NSTATE * RG_NSTATE);
    A[RG_X][RG_VX] = A[RG_Y][RG_VY] = A[RG_Z][RG_VZ] = 1;
    A[RG_PSI][RG_DPSI] = A[RG_THETA][RG_DTHETA] = A[RG_PHI][RG_DPHI] = 1;
    for (int r = 0; r < 3; r++) {
        A[RG_VX + r][RG_PSI] = dot3(Rps[r], F) / m;
        A[RG_VX + r][RG_THETA] = dot3(Rth[r], F) / m;
        A[RG_VX + r][RG_PHI] = dot3(Rph[r], F) / m;
    }

    // psi'' = n / (I_t cos theta)
    double ic = 1.0 / (it * cth);
    double n = M[2] * cph + M[1] * sph + ia * (dph * dth - dps * dth * sth) + 2.0 * it * dps * dth * sth;
    double psidd = n * ic;
    double ps_th = (2.0 * it - ia) * dps * dth * cth * ic + psidd * sth / cth;
    double ps_ph = (M[1] * cph - M[2] * sph) * ic;
    double ps_dps = (2.0 * it - ia) * dth * sth * ic;
    double ps_dth = (ia * (dph - dps * sth) + 2.0 * it * dps * sth) * ic;
    double ps_dph = ia * dth * ic;
    A[RG_DPSI][RG_THETA] = ps_th;
    A[RG_DPSI][RG_PHI] = ps_ph;
    A[RG_DPSI][RG_DPSI] = ps_dps;
    A[RG_DPSI][RG_DTHETA] = ps_dth;
    A[RG_DPSI][RG_DPHI] = ps_dph;

    // theta'' = ((I_a - I_t) psi'^2 s c - I_a phi' psi' c + M_y c phi - M_z s phi) / I_t
    A[RG_DTHETA][RG_THETA] = ((ia - it) * dps * dps * (cth * cth - sth * sth) + ia * dph * dps * sth) / it;
    A[RG_DTHETA][RG_PHI] = (-M[1] * sph - M[2] * cph) / it;
    A[RG_DTHETA][RG_DPSI] = (2.0 * (ia - it) * dps * sth * cth - ia * dph * cth) / it;
    A[RG_DTHETA][RG_DPHI] = -ia * dps * cth / it;

    // phi'' = M_x / I_a + psi' theta' cos theta + sin theta psi''
    A[RG_DPHI][RG_THETA] = -dps * dth * sth + cth * psidd + sth * ps_th;
    A[RG_DPHI][RG_PHI] = sth * ps_ph;
    A[RG_DPHI][RG_DPSI] = dth * cth + sth * ps_dps;
    A[RG_DPHI][RG_DTHETA] = dps * cth + sth * ps_dth;
    A[RG_DPHI][RG_DPHI] = sth * ps_dph;

    if (!B)
        return;
    memset(B, 0, sizeof(double) * RG_NSTATE * RG_MAX_ENGINES);
    for (int i = 0; i < p->n_engines; i++) {
        double d[3], mo[3];
        rg_engine_unit(p, i, d, mo);
        for (int r = 0; r < 3; r++)
            B[RG_VX + r][i] = dot3(R[r], d) / m;
        double ps_u = (mo[2] * cph + mo[1] * sph) * ic;
        B[RG_DPSI][i] = ps_u;
        B[RG_DTHETA][i] = (mo[1] * cph - mo[2] * sph) / it;
        B[RG_DPHI][i] = mo[0] / ia + sth * ps_u;
    }
}

/* A step h for a variable at v such that v + h and v - h are exact neighbours of v. */
static double step(double v)
{
    double h = cbrt(DBL_EPSILON) * fmax(fabs(v), 1.0);
    volatile double t = v + h;
    return t - v;
}

static void central(const rg_params *p, const double s[RG_NSTATE], const double *u, double A[RG_NSTATE][RG_NSTATE],
                    double B[RG_NSTATE][RG_MAX_ENGINES])
{
    double x[RG_NSTATE], fp[RG_NSTATE], fm[RG_NSTATE], uu[RG_MAX_ENGINES];
    for (int j = 0; j < RG_NSTATE; j++) {
        double h = step(s[j]);
        memcpy(x, s, sizeof x);
        x[j] = s[j] + h;
        rg_lin_rhs(p, x, u, fp);
        x[j] = s[j] - h;
        rg_lin_rhs(p, x, u, fm);
        for (int r = 0; r < RG_NSTATE; r++)
            A[r][j] = (fp[r] - fm[r]) / (2.0 * h);
    }
    if (!B)
        return;
    memset(B, 0, sizeof(double) * RG_NSTATE * RG_MAX_ENGINES);
    for (int i = 0; i < p->n_engines; i++) {
        double h = step(u[i]);
        memcpy(uu, u, (size_t)p->n_engines * sizeof *uu);
        uu[i] = u[i] + h;
        rg_lin_rhs(p, s, uu, fp);
        uu[i] = u[i] - h;
        rg_lin_rhs(p, s, uu, fm);
        for (int r = 0; r < RG_NSTATE; r++)
            B[r][i] = (fp[r] - fm[r]) / (2.0 * h);
    }
}

int rg_jacobian(const rg_params *p, const double s[RG_NSTATE], const double *u, int method,
                double A[RG_NSTATE][RG_NSTATE], double B[RG_NSTATE][RG_MAX_ENGINES])
{
    if (!p || !s || !u || !A || p->n_engines < 0 || p->n_engines > RG_MAX_ENGINES)
        return RG_EINVAL;
    if (method == RG_JAC_ANALYTIC)
        analytic(p, s, u, A, B);
    else if (method == RG_JAC_CENTRAL)
        central(p, s, u, A, B);
    else
        return RG_EINVAL;
    return RG_OK;
}

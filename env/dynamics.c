#include <math.h>

#include "rhs.h"

const char *rg_failure_name(int failure)
{
    switch (failure) {
    case RG_FAILURE_NONE: return "none";
    case RG_FAILURE_TILT: return "tilt";
    case RG_FAILURE_CRASH: return "crash";
    case RG_FAILURE_NONFINITE: return "nonfinite";
    case RG_FAILURE_GIMBAL: return "gimbal_lock";
    default: return "unknown";
    }
}

void rg_wrench(const rg_params *p, uint32_t mask, double F[3], double M[3])
{
    // Each sum starts at +0 and so never becomes -0: adding an engine's 0 + t is adding its t.
    F[0] = F[1] = F[2] = 0;
    M[0] = M[1] = M[2] = 0;
    for (int i = 0; i < p->n_engines; i++) {
        if (!((mask >> i) & 1u))
            continue;
        double w[6];
        rg_engine_wrench(p, i, w);
        for (int k = 0; k < 3; k++) {
            F[k] += w[k];
            M[k] += w[3 + k];
        }
    }
}

void rg_derivative(const rg_params *p, const double F[3], const double M[3], const double s[RG_NSTATE],
                   double ds[RG_NSTATE])
{
    rg_coef c;
    rg_coef_init(&c, p);
    rg_rhs(&c, F, M, s, ds, NULL);
}

void rg_integrate(const rg_params *p, int integrator, const double F[3], const double M[3], double h,
                  double s[RG_NSTATE])
{
    rg_coef c;
    rg_coef_init(&c, p);
    if (integrator == RG_EULER)
        rg_euler_step(&c, F, M, h, s, NULL);
    else
        rg_rk4_step(&c, F, M, h, s, NULL);
}

void rg_rotation(double psi, double theta, double phi, double R[3][3])
{
    double sps, cps, sth, cth, sph, cph;
    rg_sincos(psi, &sps, &cps);
    rg_sincos(theta, &sth, &cth);
    rg_sincos(phi, &sph, &cph);
    R[0][0] = cps * cth;
    R[0][1] = cps * sth * sph - sps * cph;
    R[0][2] = cps * sth * cph + sps * sph;
    R[1][0] = sps * cth;
    R[1][1] = sps * sth * sph + cps * cph;
    R[1][2] = sps * sth * cph - cps * sph;
    R[2][0] = -sth;
    R[2][1] = cth * sph;
    R[2][2] = cth * cph;
}

double rg_tilt(const double s[RG_NSTATE])
{
    double c = cos(s[RG_PSI]) * cos(s[RG_THETA]);
    return acos(fmax(-1.0, fmin(1.0, c)));
}

void rg_body_rates(const double s[RG_NSTATE], double pqr[3])
{
    double sth = sin(s[RG_THETA]), cth = cos(s[RG_THETA]), sph = sin(s[RG_PHI]), cph = cos(s[RG_PHI]);
    double dps = s[RG_DPSI], dth = s[RG_DTHETA], dph = s[RG_DPHI];
    pqr[0] = dph - dps * sth;
    pqr[1] = dth * cph + dps * cth * sph;
    pqr[2] = -dth * sph + dps * cth * cph;
}

void rg_angular_momentum(const rg_params *p, const double s[RG_NSTATE], double L[3])
{
    double pqr[3], R[3][3];
    rg_body_rates(s, pqr);
    rg_rotation(s[RG_PSI], s[RG_THETA], s[RG_PHI], R);
    double hb[3] = {p->inertia_a * pqr[0], p->inertia_t * pqr[1], p->inertia_t * pqr[2]};
    for (int i = 0; i < 3; i++)
        L[i] = R[i][0] * hb[0] + R[i][1] * hb[1] + R[i][2] * hb[2];
}

double rg_rotational_energy(const rg_params *p, const double s[RG_NSTATE])
{
    double pqr[3];
    rg_body_rates(s, pqr);
    return 0.5 * (p->inertia_a * pqr[0] * pqr[0] + p->inertia_t * (pqr[1] * pqr[1] + pqr[2] * pqr[2]));
}

double rg_vertical_bound(const rg_params *p, double T)
{
    double fx = 0;
    for (int i = 0; i < p->n_engines; i++)
        if ((p->always_on >> i) & 1u)
            fx += p->force[i][0];
    double a = fx / p->mass - p->gravity;
    return a > 0 ? 0.5 * a * T * T : 0.0;
}

/* The largest |F| over the engine combinations the agent can choose (always-on engines always
 * fire): exact for up to 8 controllable engines, else the triangle inequality's bound. */
static double largest_force(const rg_params *p)
{
    uint32_t all = p->n_engines >= 32 ? 0xffffffffu : (1u << p->n_engines) - 1u;
    uint32_t ctrl = all & ~p->always_on;
    if (__builtin_popcount(ctrl) > 8) {
        double F[3], M[3], sum;
        rg_wrench(p, p->always_on, F, M);
        sum = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
        for (int i = 0; i < p->n_engines; i++)
            if ((ctrl >> i) & 1u)
                sum += sqrt(p->force[i][0] * p->force[i][0] + p->force[i][1] * p->force[i][1] +
                            p->force[i][2] * p->force[i][2]);
        return sum;
    }
    double best = 0;
    uint32_t sub = 0;
    do { // every subset of ctrl, the empty one included
        double F[3], M[3];
        rg_wrench(p, p->always_on | sub, F, M);
        best = fmax(best, sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]));
        sub = (sub - ctrl) & ctrl;
    } while (sub != 0);
    return best;
}

double rg_altitude_ceiling(const rg_params *p, double T) { return rg_ceiling_of_force(p, T, largest_force(p)); }

double rg_ceiling_of_force(const rg_params *p, double T, double force)
{
    // No vertical acceleration exceeds A = |F|max / m - g, and the pad only ever removes downward
    // speed, so X(t) - X(0) <= v t + A t^2 / 2 with v the initial upward speed (0 if downward).
    double A = force / p->mass - p->gravity;
    double v = fmax(p->initial[RG_VX], 0.0);
    double best = fmax(0.0, v * T + 0.5 * A * T * T);
    if (A < 0) {
        double t = -v / A;
        if (t < T)
            best = fmax(best, v * t + 0.5 * A * t * t);
    }
    return best;
}

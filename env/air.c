/* The air's constants of a flight (air.h): the atmospheres' layer tables, the aerodynamic and
 * wind constants. Plain IEEE arithmetic (rg_exp, rg_log, rg_sincos), as in the kernel, so the rows
 * are the same bits whatever libm the machine has. */
#include <string.h>

#include "air.h"
#include "rhs.h"

/* US Standard Atmosphere 1976 (NOAA-S/T 76-1562): sea-level values, g0 M0 / R*, the Earth's
 * radius for geopotential altitude, and the first layers' bases (m') and lapse rates (K/m'). */
#define US76_T0 288.15
#define US76_P0 101325.0
#define US76_M0 0.0289644 // kg/mol
#define US76_R 8.31432    // J/(mol K)
#define US76_G0 9.80665   // m/s^2
#define US76_RADIUS 6356766.0
#define US76_TOP 32000.0
static const double us76_base[RG_AIR_LAYERS] = {0.0, 11000.0, 20000.0};
static const double us76_lapse[RG_AIR_LAYERS] = {-0.0065, 0.0, 0.001};

/* NASA Glenn's Mars model (grc.nasa.gov/WWW/k-12/airplane/atmosmrm.html): p = 0.699
 * exp(-0.00009 h) kPa, T = t0 + lapse h (deg C) in each of two layers, rho = p / (0.1921 (T +
 * 273.1)). Held above 100 km (T stays above 0 K below 112 km). */
#define MARS_P 0.699 // kPa
#define MARS_K 0.00009
#define MARS_R 0.1921
#define MARS_SPLIT 7000.0
#define MARS_TOP 100000.0
static const double mars_t0[2] = {-31.0, -23.4}, mars_lapse[2] = {-0.000998, -0.00222};

/* A layer's base (H above which it holds, beyond the first), and its rho = r0 exp(b H + c ln(1 + d H)). */
static void set_layer(double a[AIR_N], int j, double r0, double b, double c, double d)
{
    a[AIR_R0 + j] = r0;
    a[AIR_B + j] = b;
    a[AIR_C + j] = c;
    a[AIR_D + j] = d;
}

static double layer_rho(const double a[AIR_N], int j, double H)
{
    return a[AIR_R0 + j] * rg_exp(a[AIR_B + j] * H + a[AIR_C + j] * rg_log(1.0 + a[AIR_D + j] * H));
}

/* The standard's layers: hydrostatic with T linear in geopotential H, each from the density at its
 * base (the layer below's at that H). With lapse L: rho = rho_b (T / T_b)^-(g0 M0 / (R* L) + 1),
 * T = T' (1 + (L / T') H), T' = T_b - L H_b; isothermal: rho = rho_b exp(-g0 M0 (H - H_b) / (R* T_b)). */
static void us1976(double a[AIR_N])
{
    const double gmr = US76_G0 * US76_M0 / US76_R;
    double tb = US76_T0, rho_b = US76_P0 * US76_M0 / (US76_R * US76_T0);
    a[AIR_INV_R] = 1.0 / US76_RADIUS;
    a[AIR_TOP] = US76_TOP;
    a[AIR_H1] = us76_base[1];
    a[AIR_H2] = us76_base[2];
    for (int j = 0; j < RG_AIR_LAYERS; j++) {
        const double hb = us76_base[j], l = us76_lapse[j];
        if (j > 0) {
            rho_b = layer_rho(a, j - 1, hb);
            tb = tb + us76_lapse[j - 1] * (hb - us76_base[j - 1]);
        }
        if (l == 0.0) {
            set_layer(a, j, rho_b * rg_exp(gmr * hb / tb), -gmr / tb, 0.0, 0.0);
        } else {
            const double tp = tb - l * hb, c = -(gmr / l + 1.0);
            set_layer(a, j, rho_b * rg_exp(c * rg_log(tp / tb)), 0.0, c, l / tp);
        }
    }
}

static void mars(double a[AIR_N])
{
    a[AIR_TOP] = MARS_TOP;
    a[AIR_H1] = MARS_SPLIT;
    a[AIR_H2] = 1e30;
    for (int j = 0; j < RG_AIR_LAYERS; j++) {
        const int k = j ? 1 : 0;
        const double tk = mars_t0[k] + 273.1; // K at h = 0
        set_layer(a, j, MARS_P / (MARS_R * tk), -MARS_K, -1.0, mars_lapse[k] / tk);
    }
}

void rg_air_rows(const rg_params *p, double a[AIR_N])
{
    memset(a, 0, AIR_N * sizeof *a);
    a[AIR_HCG] = 0.5 * p->height;
    a[AIR_H1] = a[AIR_H2] = 1e30;
    if (p->atmosphere == RG_ATMOSPHERE_US1976)
        us1976(a);
    else if (p->atmosphere == RG_ATMOSPHERE_MARS)
        mars(a);
    else if (p->atmosphere == RG_ATMOSPHERE_CONSTANT)
        a[AIR_R0] = p->density;
    a[AIR_KA] = 0.5 * p->drag_coefficient * p->reference_area;
    a[AIR_KN] = 0.5 * p->normal_slope * p->reference_area;
    a[AIR_XCP] = p->centre_of_pressure;
    if (p->wind_roughness > 0) {
        double s, c;
        const double w = p->wind_speed / rg_log(RG_WIND_REF / p->wind_roughness);
        rg_sincos(p->wind_direction, &s, &c);
        a[AIR_WY] = w * c;
        a[AIR_WZ] = w * s;
        a[AIR_LNZ0] = rg_log(p->wind_roughness);
    }
}

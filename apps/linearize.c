/* linearize: the paper's linear model about its operating point (section II.F): A, B, C, D, the
 * residual, the eigenvalues and stability (section III.C); --compare flies it against the
 * nonlinear model (section III.B). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_opts.h"
#include "cli_signal.h"
#include "io.h"
#include "masks.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "rocketgym/sim.h"
#include "rocketgym/version.h"
#include "situation.h"

static const char *const TOOL = "linearize";

static const struct cli_tool tool;

/* The settings, as the options leave them. */
typedef struct settings {
    const char *config, *out;
    long situation;
    double scale;
    int json, compare;
} settings;

#define OFF(f) offsetof(settings, f)
static const cli_option options[] = {
    {"config", "FILE", CLI_TEXT, OFF(config), 0, 0, "builtin:paper", "config JSON, or builtin:NAME", 0, NULL},
    {"situation", "N", CLI_LONG, OFF(situation), 1, 4, NULL,
     "the paper's Table I: 1 M1D+T1+T2, 2 M1D, 3 M1D+T1, 4 M1D+T2", 0, NULL},
    {"json", NULL, CLI_FLAG, OFF(json), 0, 0, NULL,
     "print states, inputs, A, B, C, D, eigenvalues, stable, operating_point, residual, equilibrium as one JSON "
     "object",
     0, NULL},
    {"compare", NULL, CLI_FLAG, OFF(compare), 0, 0, NULL,
     "also fly the nonlinear and the linear model side by side (no launch pad) over the config's sim.duration, "
     "sim.dt, sim.integrator; needs --out",
     0, NULL},
    {"out", "FILE", CLI_TEXT, OFF(out), 0, 0, NULL,
     "with --compare: CSV t,x_nonlinear,x_linear,y_nonlinear,y_linear,z_nonlinear,z_linear (gzipped when FILE "
     "ends in .gz; written atomically)",
     0, NULL},
    {"input-scale", "K", CLI_REAL, OFF(scale), 0, 1e6, NULL,
     "with --compare: multiply the main engine's (M1D's) force by K in both models (the paper's Lambda > Lambda0)", 0,
     NULL},
};

static void epilog(FILE *f)
{
    fprintf(f,
            "A and B are analytic (the differentiated equations of motion; tests check them against\n"
            "central differences). Eigenvalues come from LAPACK dgeev; the model is unstable when a real\n"
            "part exceeds %g.\n",
            RG_STABILITY_TOL);
}

/* A number for a matrix cell: exact zeros as 0, small entries in exponent form. */
static void cell(double v)
{
    if (v == 0)
        printf(" %10s", "0");
    else if (fabs(v) >= 1e-3 && fabs(v) < 1e5)
        printf(" %10.4f", v);
    else
        printf(" %10.3e", v);
}

static void print_matrix(const char *title, int rows, int cols, const double *a, int stride, const char *const *rnames,
                         const char *const *cnames)
{
    printf("%s\n%-8s", title, "");
    for (int j = 0; j < cols; j++)
        printf(" %10s", cnames[j]);
    printf("\n");
    for (int i = 0; i < rows; i++) {
        printf("%-8s", rnames[i]);
        for (int j = 0; j < cols; j++)
            cell(a[i * stride + j]);
        printf("\n");
    }
    printf("\n");
}

static void print_text(const rg_model *m, const rg_params *p, int situation, const rg_linear *lin)
{
    const char *states[RG_NSTATE], *inputs[RG_MAX_ENGINES], *outputs[RG_NOUTPUT] = {"x", "y", "z"};
    char names[RG_MAX_ENGINES * (RG_MAX_NAME + 1) + 8];
    for (int j = 0; j < RG_NSTATE; j++)
        states[j] = rg_state_name(j);
    for (int i = 0; i < lin->n_inputs; i++)
        inputs[i] = rg_model_engine_name(m, i);
    rg_mask_names(m, lin->mask, names, sizeof names);
    printf("Linearization of %s, situation %d (%s firing)\n\n", rg_model_label(m), situation, names);
    printf("Operating point x0 (every state zero except X):\n ");
    for (int j = 0; j < RG_NSTATE; j++)
        printf(" %s=%g", states[j], lin->x0[j]);
    printf("\nInputs u0 (N):\n ");
    for (int i = 0; i < lin->n_inputs; i++)
        printf(" %s=%g", inputs[i], lin->u0[i]);
    printf("\n\nResidual f(x0, u0) (the state derivative at the operating point):\n ");
    for (int j = 0; j < RG_NSTATE; j++)
        printf(" %s'=%.4g", states[j], lin->f0[j]);
    printf("\n");
    if (lin->equilibrium) {
        printf("The operating point is an equilibrium: f(x0, u0) = 0.\n\n");
    } else {
        double thrust = 0;
        for (int i = 0; i < lin->n_inputs; i++)
            if ((lin->mask >> i) & 1u)
                thrust += p->force[i][0];
        double weight = p->mass * p->gravity;
        printf("NOT an equilibrium: f(x0, u0) != 0 (largest |component| %.4g).\n", lin->residual_norm);
        printf("  Axial thrust %g N is %s the weight %g N: the rocket accelerates %s.\n", thrust,
               thrust < weight   ? "below"
               : thrust > weight ? "above"
                                 : "equal to",
               weight,
               thrust < weight   ? "downwards"
               : thrust > weight ? "upwards"
                                 : "not at all vertically");
        if (fabs(lin->f0[RG_VY]) + fabs(lin->f0[RG_VZ]) + fabs(lin->f0[RG_DPSI]) + fabs(lin->f0[RG_DTHETA]) +
                fabs(lin->f0[RG_DPHI]) >
            0)
            printf("  The firing thrusters push it sideways and turn it.\n");
        printf("  As in the paper, the linear model keeps the residual as a constant input:\n"
               "  dx' = A dx + B du + f(x0, u0).\n\n");
    }
    print_matrix("A = df/dx", RG_NSTATE, RG_NSTATE, &lin->A[0][0], RG_NSTATE, states, states);
    print_matrix("B = df/du (u = engine force magnitudes, N)", RG_NSTATE, lin->n_inputs, &lin->B[0][0], RG_MAX_ENGINES,
                 states, inputs);
    print_matrix("C (outputs X, Y, Z)", RG_NOUTPUT, RG_NSTATE, &lin->C[0][0], RG_NSTATE, outputs, states);
    print_matrix("D", RG_NOUTPUT, lin->n_inputs, &lin->D[0][0], RG_MAX_ENGINES, outputs, inputs);
    printf("eig(A) =\n");
    for (int j = 0; j < RG_NSTATE; j++) {
        double re = fabs(lin->eig_re[j]) < 5e-5 ? 0.0 : lin->eig_re[j];
        double im = fabs(lin->eig_im[j]) < 5e-5 ? 0.0 : lin->eig_im[j];
        printf("  %8.4f %c %.4fi\n", re, im < 0 ? '-' : '+', fabs(im));
    }
    if (!lin->stable)
        printf("\nUnstable: an eigenvalue has a positive real part (largest %.4g > %g).\n", lin->max_real,
               RG_STABILITY_TOL);
    else if (lin->max_real < -RG_STABILITY_TOL)
        printf("\nAsymptotically stable: every eigenvalue has a negative real part (largest %.4g).\n", lin->max_real);
    else
        printf("\nNot unstable by the eigenvalue test (no real part above %g), but eigenvalues on the imaginary\n"
               "axis: at best marginally stable (repeated zero eigenvalues let the positions drift).\n",
               RG_STABILITY_TOL);
}

static void json_row(const double *a, int n)
{
    printf("[");
    for (int j = 0; j < n; j++) {
        printf("%s", j ? ", " : "");
        cli_json_number(a[j]);
    }
    printf("]");
}

static void json_matrix(const char *key, int rows, int cols, const double *a, int stride)
{
    printf("  \"%s\": [", key);
    for (int i = 0; i < rows; i++) {
        printf("%s", i ? ",\n        " : "");
        json_row(a + (size_t)i * (size_t)stride, cols);
    }
    printf("],\n");
}

/* Prints s as a JSON string. */
static void json_string(const char *s)
{
    putchar('"');
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\')
            printf("\\%c", *c);
        else if (*c < 0x20)
            printf("\\u%04x", *c);
        else
            putchar(*c);
    }
    putchar('"');
}

static void print_json(const rg_model *m, int situation, const rg_linear *lin)
{
    printf("{\n  \"config\": ");
    json_string(rg_model_label(m));
    printf(",\n  \"situation\": %d,\n  \"states\": [", situation);
    for (int j = 0; j < RG_NSTATE; j++)
        printf("%s\"%s\"", j ? ", " : "", rg_state_name(j));
    printf("],\n  \"inputs\": [");
    for (int i = 0; i < lin->n_inputs; i++)
        printf("%s\"%s\"", i ? ", " : "", rg_model_engine_name(m, i));
    printf("],\n  \"firing\": [");
    for (int i = 0, first = 1; i < lin->n_inputs; i++)
        if ((lin->mask >> i) & 1u) {
            printf("%s\"%s\"", first ? "" : ", ", rg_model_engine_name(m, i));
            first = 0;
        }
    printf("],\n");
    json_matrix("A", RG_NSTATE, RG_NSTATE, &lin->A[0][0], RG_NSTATE);
    json_matrix("B", RG_NSTATE, lin->n_inputs, &lin->B[0][0], RG_MAX_ENGINES);
    json_matrix("C", RG_NOUTPUT, RG_NSTATE, &lin->C[0][0], RG_NSTATE);
    json_matrix("D", RG_NOUTPUT, lin->n_inputs, &lin->D[0][0], RG_MAX_ENGINES);
    printf("  \"eigenvalues\": [");
    for (int j = 0; j < RG_NSTATE; j++) {
        printf("%s", j ? ", " : "");
        json_row((const double[]){lin->eig_re[j], lin->eig_im[j]}, 2);
    }
    printf("],\n  \"max_real_part\": ");
    cli_json_number(lin->max_real);
    printf(",\n  \"stable\": %s,\n", lin->stable ? "true" : "false");
    printf("  \"operating_point\": {\"x\": ");
    json_row(lin->x0, RG_NSTATE);
    printf(", \"u\": ");
    json_row(lin->u0, lin->n_inputs);
    printf("},\n  \"residual\": ");
    json_row(lin->f0, RG_NSTATE);
    printf(",\n  \"equilibrium\": %s\n}\n", lin->equilibrium ? "true" : "false");
}

typedef struct writer {
    rg_ofile *f;
} writer;

static int write_row(void *user, double t, const double nl[RG_NSTATE], const double li[RG_NSTATE])
{
    writer *w = user;
    return rg_ofile_printf(w->f, "%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", t, nl[RG_X], li[RG_X], nl[RG_Y],
                           li[RG_Y], nl[RG_Z], li[RG_Z])
               ? RG_EIO
               : 0;
}

static int compare(const rg_model *m, const rg_params *p, const rg_task *task, const rg_linear *lin, double scale,
                   const char *out)
{
    char err[RG_ERRLEN];
    double u[RG_MAX_ENGINES];
    int main_engine = rg_model_engine_index(m, "M1D"); // present: the situations need it
    memcpy(u, lin->u0, sizeof u);
    if (main_engine >= 0)
        u[main_engine] *= scale;
    rg_sim_opts o;
    rg_sim_opts_from_model(m, task, &o);
    if (o.duration / o.dt > 1e7) {
        cli_error(TOOL, "%g s at dt %g is over the limit of 10^7 steps", o.duration, o.dt);
        return RG_EXIT_USAGE;
    }
    writer w = {NULL};
    int slot;
    if (cli_ofile_open(out, -1, &w.f, &slot, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return RG_EXIT_USAGE;
    }
    rg_ofile_printf(w.f, "t,x_nonlinear,x_linear,y_nonlinear,y_linear,z_nonlinear,z_linear\n");
    rg_sim_result r;
    int rc = rg_linear_compare(p, lin, u, &o, write_row, &w, &r);
    if (rc)
        return cli_write_failed(TOOL, w.f, rc, "comparison");
    if (cli_ofile_commit(w.f, slot, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        return RG_EXIT_FAIL;
    }
    if (r.failure != RG_FAILURE_NONE)
        fprintf(stderr, "linearize: note: the nonlinear flight ended at t = %g s (%s); the CSV stops there\n",
                r.end_time, rg_failure_name(r.failure));
    return RG_EXIT_OK;
}

static int run(void *settings_, const cli_run *r)
{
    const settings *a = settings_;
    if (a->compare && !a->out) {
        cli_error(TOOL, "--compare needs --out FILE");
        return cli_usage_error(TOOL);
    }
    if (!a->compare && (a->out || cli_given(&tool, r, "input-scale"))) {
        cli_error(TOOL, "%s only goes with --compare", a->out ? "--out" : "--input-scale");
        return cli_usage_error(TOOL);
    }
    rg_model *m = cli_model(TOOL, a->config, "paper");
    if (!m)
        return RG_EXIT_USAGE;
    int status = RG_EXIT_USAGE;
    char err[RG_ERRLEN];
    uint32_t mask;
    rg_params p;
    rg_task task;
    rg_linear lin;
    rg_model_nominal(m, &p, &task);
    if (rg_situation_mask(m, (int)a->situation, &mask, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        goto done;
    }
    int rc = rg_linearize(&p, mask, RG_JAC_ANALYTIC, &lin);
    if (rc == RG_ENUMERIC) { // the config's numbers, not a failure of ours: bad input
        cli_error(TOOL,
                  "%s: the linearization is not finite (inf or nan): the config's magnitudes overflow or "
                  "underflow the equations",
                  rg_model_label(m));
        goto done;
    }
    if (rc) {
        cli_error(TOOL, "linearization failed: %s", rg_strerror(rc));
        status = RG_EXIT_FAIL;
        goto done;
    }
    if (a->compare && (status = compare(m, &p, &task, &lin, a->scale, a->out)) != RG_EXIT_OK)
        goto done;
    if (a->json)
        print_json(m, (int)a->situation, &lin);
    else
        print_text(m, &p, (int)a->situation, &lin);
    status = RG_EXIT_OK; // cli_main checks that stdout was written
done:
    rg_model_free(m);
    return status;
}

static const settings defaults = {.situation = 1, .scale = 1.0};

static const cli_tool tool = {
    TOOL,
    "Usage: linearize [--config FILE] [--situation 1..4] [--json]\n"
    "                 [--compare --out FILE [--input-scale K]]\n"
    "Linearize the config's nominal rocket about the paper's operating point: every state zero\n"
    "except X, the situation's engines firing at their configured force magnitudes.\n"
    "dx' = A dx + B du + f(x0, u0), y = C x + D u, with u = each engine's force magnitude (N).\n",
    options,
    sizeof options / sizeof options[0],
    epilog,
    "internal failure (I/O, numerics)",
    NULL,
    &defaults,
    sizeof defaults,
    run,
};

int main(int argc, char **argv) { return cli_main(&tool, argc, argv); }

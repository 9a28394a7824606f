/* Analysis of the model (paper sections II.F-G, III.B-D): linearization about the paper's operating
 * point (Jacobians, eigenvalues, linear against nonlinear flights) and global sensitivity analysis
 * (Sobol indices from the Saltelli design with bootstrap confidence intervals).
 * Nothing here prints or keeps global state; every random stream is derived from (seed, index). */
#ifndef RG_ANALYSIS_H
#define RG_ANALYSIS_H

#include <stddef.h>
#include <stdint.h>

#include "rocketgym/comm.h"
#include "rocketgym/export.h"
#include "rocketgym/model.h"
#include "rocketgym/physics.h"
#include "rocketgym/rng.h"
#include "rocketgym/sim.h"
#include "rocketgym/vec.h"

/* Outputs of the linear model: the positions X, Y, Z (the paper's Figure 9). */
#define RG_NOUTPUT 3
/* An eigenvalue whose real part exceeds this (1/s) makes the linear model unstable. */
#define RG_STABILITY_TOL 1e-9
/* Most base samples of one sensitivity study (worker threads: at most RG_MAX_THREADS, vec.h). */
#define RG_MAX_SAMPLES INT64_C(10000000)

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- linearization */

/* How rg_jacobian differentiates. */
enum {
    RG_JAC_ANALYTIC = 0, // the differentiated equations of motion, at any state
    RG_JAC_CENTRAL = 1   // central differences, step cbrt(eps) * max(|v|, 1) per variable
};

/* A linear model dx' = A dx + B du + f0 about (x0, u0), with y = C x + D u. Inputs are the engines
 * in config order: u[i] is engine i's force magnitude along its configured direction. */
typedef struct rg_linear {
    int n_inputs;                         // engines (columns of B and D)
    uint32_t mask;                        // engines firing at the operating point
    double x0[RG_NSTATE];                 // operating state: zero except X (m, m/s, rad, rad/s)
    double u0[RG_MAX_ENGINES];            // N, force magnitudes at the operating point (0 when off)
    double f0[RG_NSTATE];                 // residual f(x0, u0) (m/s, m/s^2, rad/s, rad/s^2)
    double A[RG_NSTATE][RG_NSTATE];       // df/dx (1/s, 1/s^2)
    double B[RG_NSTATE][RG_MAX_ENGINES];  // df/du (m/s^2 per N, rad/s^2 per N)
    double C[RG_NOUTPUT][RG_NSTATE];      // y = (X, Y, Z) (1)
    double D[RG_NOUTPUT][RG_MAX_ENGINES]; // zero (m per N)
    double eig_re[RG_NSTATE];             // 1/s, eigenvalues of A: zeros first, then by real part
    double eig_im[RG_NSTATE];             // 1/s, imaginary parts (conjugates: + before -)
    double max_real;                      // 1/s, largest real part
    double residual_norm;                 // max |f0[j]| (mixed units)
    int stable;                           // 1 when max_real <= RG_STABILITY_TOL
    int equilibrium;                      // 1 when f0 is zero: (x0, u0) is a true equilibrium
} rg_linear;

/* Writes f(s, u) = ds/dt with engine i pushing u[i] N along the unit vector of its configured force
 * (an engine configured with zero force pushes nothing); u has p->n_engines entries. */
RG_API void rg_lin_rhs(const rg_params *p, const double s[RG_NSTATE], const double *u, double ds[RG_NSTATE]);

/* Writes A = df/ds and B = df/du (columns 0..n_engines-1) at (s, u) with RG_JAC_ANALYTIC or
 * RG_JAC_CENTRAL. B may be NULL. Returns 0, or RG_EINVAL for a NULL argument or unknown method. */
RG_API int rg_jacobian(const rg_params *p, const double s[RG_NSTATE], const double *u, int method,
                       double A[RG_NSTATE][RG_NSTATE], double B[RG_NSTATE][RG_MAX_ENGINES]);

/* Writes the eigenvalues of A (LAPACK dgeev) in rg_linear's order. Returns 0, or RG_ENUMERIC
 * when A is not finite or LAPACK fails. */
RG_API int rg_eigenvalues(const double A[RG_NSTATE][RG_NSTATE], double re[RG_NSTATE], double im[RG_NSTATE]);

/* Linearizes p about the paper's operating point: every state zero except X = p->initial[RG_X],
 * the engines of mask firing at their configured force magnitudes. Fills everything in *out.
 * Returns 0, RG_EINVAL (bad argument, mask naming no engine of p) or RG_ENUMERIC (an operating
 * input, residual, A or B entry is not finite: p's magnitudes overflow or underflow the equations;
 * *out then holds the values computed so far). */
RG_API int rg_linearize(const rg_params *p, uint32_t mask, int method, rg_linear *out);

/* Called once per row of rg_linear_compare with the time (s) and both states. A non-zero return
 * stops the comparison and is returned. */
typedef int (*rg_compare_fn)(void *user, double t, const double nonlinear[RG_NSTATE], const double linear[RG_NSTATE]);

/* Flies from lin->x0, for opts->duration s (opts->ground is ignored: no pad, as in the paper), the
 * nonlinear model with the engines of lin->mask pushing u[i] N, and beside it the linear model
 * dx' = A dx + B (u - u0) + f0 with the same integrator and steps. u has lin->n_inputs entries
 * (entries outside lin->mask are ignored). row may be NULL; *out describes the nonlinear flight,
 * which may end early at a failure (rg_sim_result.failure). Returns 0, RG_EINVAL, or row's return. */
RG_API int rg_linear_compare(const rg_params *p, const rg_linear *lin, const double *u, const rg_sim_opts *opts,
                             rg_compare_fn row, void *user, rg_sim_result *out);

/* ------------------------------------------------------- Saltelli design and Sobol indices */

/* Draws one point of k inputs into x from rng. Called from several threads at once. */
typedef void (*rg_draw_fn)(void *user, rg_rng *rng, double *x);

/* Returns the objective at the point x. Called from several threads at once. */
typedef double (*rg_objective_fn)(void *user, const double *x);

/* Writes the objective at the n points x[i k .. i k + k) into y[i] (i < n <= RG_SALTELLI_GROUP).
 * Called from several threads at once. Returns 0 or a negative code, which ends the design. */
typedef int (*rg_objective_batch_fn)(void *user, int64_t n, const double *x, double *y);

/* Points of one call of an rg_objective_batch_fn: the whole samples (k + 2 points each) that fit. */
#define RG_SALTELLI_GROUP 64

/* Told how far a int64_t computation is: done of total units of what ("samples" for a design's
 * flights, "bootstrap replicates" for the intervals; static strings). Called from the
 * computation's threads, never from two at once, at no fixed rate (after each group of samples
 * or each replicate: often; a drawing callback rate-limits itself), done never decreasing, and
 * at the end of each part once more from the calling thread with final = 1 and done = total. It
 * must not call back into the computation; it cannot stop it. */
typedef void (*rg_progress_fn)(void *user, const char *what, int64_t done, int64_t total, int final);

/* Returns the seed of stream index of a study seeded with seed: seed ^ splitmix64(index). */
RG_API uint64_t rg_stream_seed(uint64_t seed, uint64_t index);

/* Evaluates samples j0 <= j < j1 of the Saltelli design of k inputs. Sample j seeds an rg_rng with
 * rg_stream_seed(seed, j), draws a then b, and evaluates f at k + 2 points: block 0 = a (matrix A),
 * block 1 = b (matrix B), block 2 + i = a with input i taken from b (matrix AB_i). Writes
 * y[(j - j0) (k + 2) + block] and, when x is not NULL, the points x[((j - j0) (k + 2) + block) k + i].
 * The result depends only on (seed, j), never on threads (1..RG_MAX_THREADS), so shards
 * of j computed anywhere concatenate to the whole. Returns 0, RG_EINVAL or RG_ETHREAD. */
RG_API int rg_saltelli_evaluate(int k, int64_t j0, int64_t j1, uint64_t seed, int threads, rg_draw_fn draw,
                                rg_objective_fn f, void *user, double *x, double *y);

/* rg_saltelli_evaluate with the objective evaluated on groups of points (the flights of several
 * samples side by side), and progress (may be NULL) told the samples done out of j1 - j0. The
 * result is the same as rg_saltelli_evaluate's with an objective that gives the same values.
 * Returns 0, RG_EINVAL, RG_ENOMEM, RG_ETHREAD or the objective's error. */
RG_API int rg_saltelli_evaluate_batch(int k, int64_t j0, int64_t j1, uint64_t seed, int threads, rg_draw_fn draw,
                                      rg_objective_batch_fn f, void *user, rg_progress_fn progress, void *puser,
                                      double *x, double *y);

/* Sobol indices of one input with their bootstrap percentile confidence intervals. */
typedef struct rg_sobol_index {
    double S1;    // first-order index, Saltelli et al. (2010) estimator
    double S1_lo; // lower end of the confidence interval of S1
    double S1_hi; // upper end
    double ST;    // total-effect index, Jansen (1999) estimator
    double ST_lo; // lower end of the confidence interval of ST
    double ST_hi; // upper end
} rg_sobol_index;

/* Estimates the k inputs' indices from the n samples y of rg_saltelli_evaluate (layout as there),
 * with V the variance of the A and B values, and level (e.g. 0.95) percentile intervals from nboot
 * resamplings of the n samples (nboot 0: intervals are the estimate itself). Replicate r draws from
 * rg_stream_seed(seed ^ 0xB007B007B007B007, r), so the result does not depend on threads. Indices
 * are NaN when V is 0. out has k entries. Returns 0, RG_EINVAL, RG_ENOMEM or RG_ETHREAD. */
RG_API int rg_sobol_indices(int k, int64_t n, const double *y, int nboot, double level, uint64_t seed, int threads,
                            rg_sobol_index *out);

/* Returns Spearman's rank correlation of x and y (n values each, ties ranked by their average), or
 * NaN when n < 2, either is constant, or memory runs out. */
RG_API double rg_spearman(const double *x, const double *y, int64_t n);

/* ------------------------------------------------------------- the sensitivity study */

/* The study's parameters (section II.G), in this order. */
enum { RG_SENS_M = 0, RG_SENS_H, RG_SENS_FMLD, RG_SENS_FLAT, RG_SENS_NPARAM };

/* Returns the name of parameter id ("m", "h", "F_mld", "F_lat"), or NULL; static. */
RG_API const char *rg_sens_param_name(int id);

/* A study: a model and its config's "sensitivity" section. Immutable; thread-safe to evaluate. */
typedef struct rg_sens rg_sens;

/* Reads the "sensitivity" section of m's config (m must outlive the study). Errors name the file
 * and key ("FILE: sensitivity.parameters.x: unknown parameter ..."). On success the caller frees
 * *out with rg_sens_free. Returns 0, RG_ECONFIG, RG_EPARSE or RG_ENOMEM. */
RG_API int rg_sens_create(const rg_model *m, rg_sens **out, char *err, size_t errlen);

/* Frees a study; NULL is allowed. */
RG_API void rg_sens_free(rg_sens *s);

/* Returns k, the number of parameters the study varies (1..4). */
RG_API int rg_sens_count(const rg_sens *s);

/* Returns the RG_SENS_* id of the i-th varied parameter (ids ascending), or -1. */
RG_API int rg_sens_id(const rg_sens *s, int i);

/* Writes the values used for parameters the study does not vary: the mass, the rocket height, the
 * main engine's force magnitude, the first lateral engine's force magnitude. */
RG_API void rg_sens_nominal(const rg_sens *s, double v[RG_SENS_NPARAM]);

/* Returns the objective: the largest altitude X (m) over a flight of the config's duration with the
 * main and lateral engines firing, mass v[0] kg, lateral engines at x = v[1]/2 m, main force
 * magnitude v[2] N, lateral magnitudes v[3] N; every other value at its nominal. NaN when the
 * flight's state stopped being finite (its numbers overflow): such a flight has no height, and
 * is never recorded as one. */
RG_API double rg_sens_max_height(const rg_sens *s, const double v[RG_SENS_NPARAM]);

/* Returns the objective at the k varied parameters x (the others nominal). */
RG_API double rg_sens_objective(const rg_sens *s, const double *x);

/* Writes rg_sens_max_height(s, v[i]) into y[i] for the n rows v (n >= 0), the flights flown side
 * by side (rg_simulate_batch): the same values, several times faster. Returns 0 or RG_ENOMEM. */
RG_API int rg_sens_max_heights(const rg_sens *s, int64_t n, const double (*v)[RG_SENS_NPARAM], double *y);

/* A finished study. x and y are laid out as by rg_saltelli_evaluate; statistics other than the
 * Sobol indices and the best flight are over the 2n independent draws (blocks A and B). */
typedef struct rg_sens_result {
    int k;                                // varied parameters
    int64_t n;                            // base samples; n (k + 2) flights
    uint64_t seed;                        // study seed
    double *x;                            // n (k + 2) k parameter values (owned)
    double *y;                            // n (k + 2) max heights, m (owned)
    rg_sobol_index index[RG_SENS_NPARAM]; // per varied parameter
    double mean[RG_SENS_NPARAM];          // per varied parameter (its unit)
    double std[RG_SENS_NPARAM];           // sample standard deviation (its unit)
    double spearman[RG_SENS_NPARAM];      // rank correlation with the max height
    double y_mean;                        // m
    double y_std;                         // m
    double y_min;                         // m
    double y_max;                         // m
    int64_t best;                         // flight index (j (k + 2) + block) of the largest height
} rg_sens_result;

/* How rg_sens_run runs a study: threads, processes, progress. Start from RG_SENS_OPTS_INIT. */
typedef struct rg_sens_opts {
    size_t size;             // sizeof(rg_sens_opts) the caller was compiled with (RG_SENS_OPTS_INIT sets it)
    int threads;             // threads flying the design, 1..RG_MAX_THREADS (default 1)
    const rg_comm *comm;     // processes to shard the samples over (NULL, the default: this one alone)
    rg_progress_fn progress; // NULL (the default), or told the samples this process flies (its shard of
                             // n under comm), then the bootstrap replicates of the intervals (none
                             // when n < 2 or the config's bootstrap is 0)
    void *user;              // progress's first argument
} rg_sens_opts;

/* The defaults of every field of rg_sens_opts, its size included. */
#define RG_SENS_OPTS_INIT                         \
    {                                             \
        sizeof(rg_sens_opts), 1, NULL, NULL, NULL \
    }

/* Runs a study of n base samples (1..RG_MAX_SAMPLES) as opts says (NULL: RG_SENS_OPTS_INIT). The
 * result depends only on (config, n, seed), never on the threads or processes. Under a comm of
 * several processes each flies a contiguous block of sample indices and every process gathers
 * the whole design, so the result is identical to one process's whatever comm->size is. On
 * success the caller frees *out with rg_sens_result_free. Returns 0, RG_EINVAL (an opts->size
 * this library does not know among them), RG_ENOMEM or RG_ETHREAD. */
RG_API int rg_sens_run(const rg_sens *s, int64_t n, uint64_t seed, const rg_sens_opts *opts, rg_sens_result *out);

/* Frees what a result owns and zeroes it; NULL is allowed. */
RG_API void rg_sens_result_free(rg_sens_result *r);

/* Writes dir/samples.csv, dir/histograms.csv and dir/summary.json, each atomically, creating dir.
 * All three or none: on a failure the ones this call wrote are removed. With r NULL (s may be
 * NULL then) it writes nothing: it checks, before a study runs, that dir and every file it would
 * make there fit the system's path limits. Returns 0, RG_EINVAL (nothing to write, a bad dir),
 * RG_ELIMIT (a path over the system's limits), RG_EIO or RG_ENOMEM with a message naming the file
 * and the reason in err. */
RG_API int rg_sens_write(const rg_sens *s, const rg_sens_result *r, const char *dir, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif

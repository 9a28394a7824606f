/* Eigenvalues of A through LAPACK's dgeev, in a stable order for printing and tests. */
#include <math.h>
#include <stdlib.h>

#include <lapacke.h>

#include "rocketgym/analysis.h"
#include "rocketgym/error.h"

typedef struct eig {
    double re, im;
    int zero; // |lambda| negligible against the matrix's scale
} eig;

/* Zeros first, then by real part ascending, then the +i member of a pair before the -i one. */
static int cmp_eig(const void *pa, const void *pb)
{
    const eig *a = pa, *b = pb;
    if (a->zero != b->zero)
        return a->zero ? -1 : 1;
    if (a->re != b->re)
        return a->re < b->re ? -1 : 1;
    if (a->im != b->im)
        return a->im > b->im ? -1 : 1;
    return 0;
}

int rg_eigenvalues(const double A[RG_NSTATE][RG_NSTATE], double re[RG_NSTATE], double im[RG_NSTATE])
{
    double a[RG_NSTATE * RG_NSTATE], wr[RG_NSTATE], wi[RG_NSTATE], vdummy[1];
    double scale = 0;
    if (!A || !re || !im)
        return RG_EINVAL;
    for (int i = 0; i < RG_NSTATE; i++)
        for (int j = 0; j < RG_NSTATE; j++) {
            if (!isfinite(A[i][j]))
                return RG_ENUMERIC;
            a[i * RG_NSTATE + j] = A[i][j];
            scale = fmax(scale, fabs(A[i][j]));
        }
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', RG_NSTATE, a, RG_NSTATE, wr, wi, vdummy, 1, vdummy, 1);
    if (info != 0)
        return RG_ENUMERIC;
    eig e[RG_NSTATE];
    for (int i = 0; i < RG_NSTATE; i++) {
        e[i].re = wr[i];
        e[i].im = wi[i];
        e[i].zero = hypot(wr[i], wi[i]) <= 1e-12 * fmax(scale, 1.0);
    }
    qsort(e, RG_NSTATE, sizeof e[0], cmp_eig);
    for (int i = 0; i < RG_NSTATE; i++) {
        re[i] = e[i].re;
        im[i] = e[i].im;
    }
    return RG_OK;
}

/* A group of cooperating processes (MPI ranks) as the library sees it. The library never calls
 * MPI itself; the tools built with RG_MPI supply this over MPI_Allgather. NULL means one process. */
#ifndef RG_COMM_H
#define RG_COMM_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rg_comm {
    int rank;  // this process, 0 .. size - 1
    int size;  // processes
    void *ctx; // the implementation's
    /* Every process contributes count doubles; out receives size x count doubles, rank-major.
     * Returns 0 or a negative code. */
    int (*allgather)(void *ctx, const double *in, int count, double *out);
} rg_comm;

#ifdef __cplusplus
}
#endif
#endif

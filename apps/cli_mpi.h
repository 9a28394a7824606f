/* MPI for the tools (--mpi): an rg_comm over MPI_COMM_WORLD. Built with -DRG_MPI=ON; otherwise
 * cli_mpi_start says so and fails. The library itself never calls MPI. */
#ifndef RG_CLI_MPI_H
#define RG_CLI_MPI_H

#include "rocketgym/agents.h"

typedef struct cli_mpi {
    rg_comm comm; // rank 0 and size 1 when MPI is not running
    int active;   // 1 between a successful cli_mpi_start and cli_mpi_stop
} cli_mpi;

/* Fills m for one process (no MPI). */
void cli_mpi_none(cli_mpi *m);

/* Initializes MPI and fills m, then has the ranks compare their arguments and input files
 * (cli_agree.h). Returns 0, or -1 after printing why (built without MPI; or the ranks differ:
 * then MPI is finalized on every rank, and each exits RG_EXIT_USAGE). */
int cli_mpi_start(const char *tool, int *argc, char ***argv, cli_mpi *m);

/* Finalizes MPI when it was started. */
void cli_mpi_stop(cli_mpi *m);

/* Ends the tool with status: a plain return without MPI; with MPI, a failure on any rank brings
 * the whole job down (MPI_Abort), and success finalizes. Returns status. */
int cli_mpi_exit(cli_mpi *m, int status);

/* Gathers count doubles per rank (MPI_Allgather); without MPI, copies. */
int cli_mpi_allgather(void *ctx, const double *in, int count, double *out);

#endif

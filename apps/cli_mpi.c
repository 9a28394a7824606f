#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_agree.h"
#include "cli_mpi.h"
#include "rocketgym/error.h"

#ifdef RG_HAVE_MPI
#include <mpi.h>
#endif

void cli_mpi_none(cli_mpi *m)
{
    m->comm.rank = 0;
    m->comm.size = 1;
    m->comm.ctx = NULL;
    m->comm.allgather = cli_mpi_allgather;
    m->active = 0;
}

int cli_mpi_allgather(void *ctx, const double *in, int count, double *out)
{
    (void)ctx;
#ifdef RG_HAVE_MPI
    int running = 0;
    MPI_Initialized(&running);
    if (running)
        return MPI_Allgather(in, count, MPI_DOUBLE, out, count, MPI_DOUBLE, MPI_COMM_WORLD) == MPI_SUCCESS ? RG_OK
                                                                                                           : RG_EIO;
#endif
    memcpy(out, in, (size_t)count * sizeof *in);
    return RG_OK;
}

int cli_mpi_start(const char *tool, int *argc, char ***argv, cli_mpi *m)
{
    cli_mpi_none(m);
#ifdef RG_HAVE_MPI
    if (MPI_Init(argc, argv) != MPI_SUCCESS) {
        cli_error(tool, "--mpi: MPI_Init failed");
        return -1;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &m->comm.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m->comm.size);
    // A failed collective returns (cli_mpi_allgather: RG_EIO) instead of killing the process, so
    // the tool stops cleanly and says why.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    m->active = 1;
    int agree = cli_agree(tool, &m->comm, *argc, *argv);
    if (agree < 0)
        cli_mpi_exit(m, RG_EXIT_FAIL);
    if (agree > 0) { // every rank knows: all stop alike, with no MPI_Abort
        cli_mpi_stop(m);
        return -1;
    }
    return 0;
#else
    (void)argc;
    (void)argv;
    cli_error(
        tool,
        "--mpi: this build has no MPI (configure with -DRG_MPI=ON, Debian packages libopenmpi-dev and openmpi-bin)");
    return -1;
#endif
}

void cli_mpi_stop(cli_mpi *m)
{
#ifdef RG_HAVE_MPI
    if (m->active)
        MPI_Finalize();
#endif
    m->active = 0;
}

int cli_mpi_exit(cli_mpi *m, int status)
{
#ifdef RG_HAVE_MPI
    if (m->active && status != 0) {
        fflush(stdout);
        fflush(stderr);
        MPI_Abort(MPI_COMM_WORLD, status);
    }
#endif
    cli_mpi_stop(m);
    return status;
}

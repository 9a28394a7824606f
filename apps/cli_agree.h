/* The ranks of a job agree on what they run: every rank must be given the same options and the
 * same input files (the content, not only the path), or the results match no one-process run.
 * --threads and --quiet are each rank's own (results do not depend on them). */
#ifndef RG_CLI_AGREE_H
#define RG_CLI_AGREE_H

#include "rocketgym/comm.h"

/* Compares argv (the options getopt_long has parsed: "--name value" or "--name=value") and the
 * content of the files the options --config, --policy, --schedule and --rows name, over the
 * ranks of comm (a collective call). Returns 0 when every rank has the same; 1 when they differ,
 * after printing on every rank one line "tool: --mpi: ..." naming the first option that differs
 * (in the order of option names) and the ranks; -1 when this rank could not take part (out of
 * memory, a failed gather: it printed why, and the job must be brought down). */
int cli_agree(const char *tool, const rg_comm *comm, int argc, char **argv);

#endif

/* rg_evaluate, and its evaluation sharded over the processes of an rg_comm: each flies a
 * contiguous block of the episodes, and every one gathers all episodes' infos (and schedules) in
 * episode order. */
#include <limits.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "policy_internal.h"
#include "rocketgym/error.h"

/* The fields of rg_info, each carried as one double (the integers exactly). */
enum { RG_F_DOUBLE, RG_F_INT32, RG_F_UINT32 };
static const struct {
    size_t off;
    int type;
} info_fields[] = {
    {offsetof(rg_info, altitude), RG_F_DOUBLE}, {offsetof(rg_info, max_altitude), RG_F_DOUBLE},
    {offsetof(rg_info, time), RG_F_DOUBLE},     {offsetof(rg_info, tilt), RG_F_DOUBLE},
    {offsetof(rg_info, bound), RG_F_DOUBLE},    {offsetof(rg_info, ceiling), RG_F_DOUBLE},
    {offsetof(rg_info, horizon), RG_F_DOUBLE},  {offsetof(rg_info, episode_return), RG_F_DOUBLE},
    {offsetof(rg_info, fired), RG_F_UINT32},    {offsetof(rg_info, steps), RG_F_INT32},
    {offsetof(rg_info, failure), RG_F_INT32},   {offsetof(rg_info, episodes), RG_F_INT32},
};
enum { RG_NFIELDS = sizeof info_fields / sizeof info_fields[0] };
_Static_assert(sizeof(rg_info) == 8 * sizeof(double) + 4 * sizeof(int32_t),
               "a field added to rg_info must be added to info_fields too");

static void pack_info(const rg_info *in, double *out)
{
    const char *b = (const char *)in;
    for (int f = 0; f < RG_NFIELDS; f++) {
        const char *p = b + info_fields[f].off;
        if (info_fields[f].type == RG_F_DOUBLE)
            memcpy(&out[f], p, sizeof(double));
        else if (info_fields[f].type == RG_F_INT32) {
            int32_t v;
            memcpy(&v, p, sizeof v);
            out[f] = v;
        } else {
            uint32_t v;
            memcpy(&v, p, sizeof v);
            out[f] = v;
        }
    }
}

static void unpack_info(const double *in, rg_info *out)
{
    char *b = (char *)out;
    for (int f = 0; f < RG_NFIELDS; f++) {
        char *p = b + info_fields[f].off;
        if (info_fields[f].type == RG_F_DOUBLE)
            memcpy(p, &in[f], sizeof(double));
        else if (info_fields[f].type == RG_F_INT32) {
            int32_t v = (int32_t)in[f];
            memcpy(p, &v, sizeof v);
        } else {
            uint32_t v = (uint32_t)in[f];
            memcpy(p, &v, sizeof v);
        }
    }
}

/* Gathers every process's schedules: the segment counts came with the infos (counts[j] for
 * episode j, rank-major blocks of chunk); each process sends its segments (times, then masks),
 * padded to the longest process's. Fills fired[episodes]. */
static int gather_schedules(const rg_comm *c, int episodes, int chunk, const int *counts, const rg_schedule *mine,
                            rg_schedule *fired)
{
    int64_t most = 0;
    for (int r = 0; r < c->size; r++) {
        int64_t n = 0;
        for (int j = r * chunk; j < episodes && j < (r + 1) * chunk; j++)
            n += counts[j];
        most = n > most ? n : most;
    }
    if (most == 0)
        return RG_OK;
    if (2 * most > INT_MAX / c->size)
        return RG_ELIMIT;
    const int w = (int)(2 * most);
    double *send = calloc((size_t)w, sizeof *send), *all = malloc((size_t)c->size * (size_t)w * sizeof *all);
    int rc = send && all ? RG_OK : RG_ENOMEM;
    const int first = c->rank * chunk;
    for (int j = first, at = 0; !rc && j < episodes && j < first + chunk; j++)
        for (int i = 0; i < mine[j - first].n; i++, at++) {
            send[at] = mine[j - first].t[i];
            send[most + at] = mine[j - first].mask[i];
        }
    if (!rc)
        rc = c->allgather(c->ctx, send, w, all);
    for (int r = 0; !rc && r < c->size; r++) {
        const double *blk = all + (size_t)r * (size_t)w;
        for (int j = r * chunk, at = 0; !rc && j < episodes && j < (r + 1) * chunk; j++)
            for (int i = 0; !rc && i < counts[j]; i++, at++)
                rc = rg_schedule_append(&fired[j], blk[at], (uint32_t)blk[most + at]);
    }
    free(send);
    free(all);
    return rc;
}

int rg_eval_share(int episodes, const rg_comm *comm)
{
    return comm && comm->size > 1 ? (episodes + comm->size - 1) / comm->size : episodes;
}

int rg_evaluate(const rg_policy *p, const rg_model *m, int episodes, uint64_t seed, const rg_eval_opts *opts,
                rg_eval_stats *out)
{
    const rg_eval_opts defaults = RG_EVAL_OPTS_INIT;
    if (opts && opts->size != sizeof *opts)
        return RG_EINVAL;
    return rg_evaluator_eval(NULL, p, m, episodes, seed, opts ? opts : &defaults, out);
}

int rg_evaluator_eval(rg_evaluator *ev, const rg_policy *p, const rg_model *m, int episodes, uint64_t seed,
                      const rg_eval_opts *o, rg_eval_stats *out)
{
    const rg_comm *comm = o->comm;
    if (!comm || comm->size == 1)
        return rg_evaluator_local(ev, p, m, episodes, seed, o, out);
    if (episodes < 1 || comm->size < 1 || comm->rank < 0 || comm->rank >= comm->size || !comm->allgather)
        return RG_EINVAL;
    rg_info *infos = o->infos;
    rg_schedule *fired = o->fired;
    const int P = comm->size, chunk = rg_eval_share(episodes, comm), first = comm->rank * chunk;
    const int count = episodes - first < chunk ? (episodes - first > 0 ? episodes - first : 0) : chunk;
    const int F = RG_NFIELDS + (fired != NULL); // the fields, then the segment count
    if ((int64_t)chunk * F + 1 > INT_MAX / P)
        return RG_ELIMIT;
    const int w = chunk * F + 1; // a process's block: its episodes, then its status
    if (fired)
        memset(fired, 0, (size_t)episodes * sizeof *fired);
    rg_info *all = infos ? infos : malloc((size_t)episodes * sizeof *all);
    rg_schedule *mine = fired ? calloc((size_t)chunk, sizeof *mine) : NULL;
    double *send = calloc((size_t)w, sizeof *send), *got = malloc((size_t)P * (size_t)w * sizeof *got);
    int *counts = fired ? calloc((size_t)P * (size_t)chunk, sizeof *counts) : NULL;
    int rc = all && send && got && (!fired || (mine && counts)) ? RG_OK : RG_ENOMEM;
    if (rc) // this process cannot take part: the caller brings the group down
        goto done;
    // Flown into the front of all (this process's block lands at first, below, after the gather).
    int st = count > 0 ? rg_evaluator_fly(ev, p, m, o->first + first, count, seed, o->threads, all, mine) : RG_OK;
    for (int k = 0; !st && k < count; k++) {
        pack_info(&all[k], send + (size_t)k * (size_t)F);
        if (fired)
            send[(size_t)k * (size_t)F + RG_NFIELDS] = mine[k].n;
    }
    send[w - 1] = st;
    if ((rc = comm->allgather(comm->ctx, send, w, got)))
        goto done;
    for (int r = 0; r < P; r++) // every process returns the first failure, so all stop together
        if (!rc && got[(size_t)r * (size_t)w + (size_t)w - 1] != 0)
            rc = (int)got[(size_t)r * (size_t)w + (size_t)w - 1];
    for (int j = 0; !rc && j < episodes; j++) {
        const double *v = got + (size_t)(j / chunk) * (size_t)w + (size_t)(j % chunk) * (size_t)F;
        unpack_info(v, &all[j]);
        if (fired)
            counts[j] = (int)v[RG_NFIELDS];
    }
    if (!rc && fired)
        rc = gather_schedules(comm, episodes, chunk, counts, mine, fired);
    if (!rc && out)
        rg_eval_stats_of(all, episodes, out);
    for (int j = 0; !rc && o->returns && j < episodes; j++)
        o->returns[j] = all[j].episode_return;
done:
    for (int k = 0; mine && k < chunk; k++)
        rg_schedule_free(&mine[k]);
    for (int j = 0; rc && fired && j < episodes; j++)
        rg_schedule_free(&fired[j]);
    if (all != infos)
        free(all);
    free(mine);
    free(send);
    free(got);
    free(counts);
    return rc;
}

/* One slice of a round's environments per thread, each with its own vector and buffers. */
#include <stdlib.h>
#include <string.h>

#include "rocketgym/error.h"
#include "slices.h"

int rg_slices_make(rg_slices *ss, const rg_model *m, int n, int parts, int align)
{
    return rg_slices_make_shared(ss, m, n, parts, parts, align);
}

int rg_slices_make_shared(rg_slices *ss, const rg_model *m, int n, int parts, int threads, int align)
{
    const size_t d = (size_t)rg_obs_size(m);
    int rc;
    memset(ss, 0, sizeof *ss);
    ss->s = calloc((size_t)parts, sizeof *ss->s);
    if (!ss->s)
        return RG_ENOMEM;
    ss->n = parts;
    for (int k = 0; k < parts; k++) {
        rg_slice *sl = &ss->s[k];
        rg_pool_slice(n, k, parts, align, &sl->lo, &sl->hi);
        size_t len = (size_t)(sl->hi - sl->lo);
        sl->obs = malloc(len * d * sizeof *sl->obs);
        sl->rew = malloc(len * sizeof *sl->rew);
        sl->act = malloc(len * sizeof *sl->act);
        sl->te = malloc(len);
        sl->tr = malloc(len);
        sl->was_done = malloc(len);
        if (!sl->obs || !sl->rew || !sl->act || !sl->te || !sl->tr || !sl->was_done)
            return RG_ENOMEM;
        if ((rc = rg_vec_create(m, (int)len, 1, &sl->vec, NULL, 0)))
            return rc;
        rg_vec_set_autoreset(sl->vec, RG_AUTORESET_DISABLED);
    }
    if ((rc = rg_pool_init(&ss->pool, threads < parts ? threads : parts)))
        return rc;
    ss->pool_ready = 1;
    return RG_OK;
}

void rg_slices_free(rg_slices *ss)
{
    for (int k = 0; ss->s && k < ss->n; k++) {
        rg_slice *sl = &ss->s[k];
        rg_vec_free(sl->vec);
        free(sl->obs);
        free(sl->rew);
        free(sl->act);
        free(sl->te);
        free(sl->tr);
        free(sl->was_done);
    }
    free(ss->s);
    if (ss->pool_ready)
        rg_pool_free(&ss->pool);
    memset(ss, 0, sizeof *ss);
}

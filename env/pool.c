#include <stdlib.h>

#include "pool.h"
#include "rocketgym/error.h"

typedef struct worker_arg {
    rg_pool *pool;
    int part;
} worker_arg;

static void *worker(void *arg)
{
    worker_arg *w = arg;
    rg_pool *p = w->pool;
    int part = w->part;
    free(w);
    uint64_t seen = 0;
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (!p->quit && p->generation == seen)
            pthread_cond_wait(&p->go, &p->mu);
        if (p->quit)
            break;
        seen = p->generation;
        rg_pool_fn fn = p->fn;
        void *ctx = p->ctx;
        pthread_mutex_unlock(&p->mu);
        fn(ctx, part, p->parts);
        pthread_mutex_lock(&p->mu);
        if (--p->pending == 0)
            pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

int rg_pool_init(rg_pool *p, int parts)
{
    p->parts = parts < 1 ? 1 : parts;
    p->threads = NULL;
    p->generation = 0;
    p->pending = 0;
    p->quit = 0;
    p->fn = NULL;
    p->ctx = NULL;
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->go, NULL);
    pthread_cond_init(&p->done, NULL);
    if (p->parts == 1)
        return RG_OK;
    p->threads = calloc((size_t)p->parts - 1, sizeof *p->threads);
    if (!p->threads) {
        p->parts = 1;
        return RG_ENOMEM;
    }
    for (int k = 1; k < p->parts; k++) {
        worker_arg *w = malloc(sizeof *w);
        if (!w || pthread_create(&p->threads[k - 1], NULL, worker, w ? (w->pool = p, w->part = k, w) : NULL)) {
            free(w);
            // Stop the workers already started.
            int started = k - 1;
            p->parts = k;
            pthread_mutex_lock(&p->mu);
            p->quit = 1;
            pthread_cond_broadcast(&p->go);
            pthread_mutex_unlock(&p->mu);
            for (int j = 0; j < started; j++)
                pthread_join(p->threads[j], NULL);
            free(p->threads);
            p->threads = NULL;
            p->parts = 1;
            p->quit = 0;
            return RG_ETHREAD;
        }
    }
    return RG_OK;
}

void rg_pool_run(rg_pool *p, rg_pool_fn fn, void *ctx)
{
    if (p->parts == 1) {
        fn(ctx, 0, 1);
        return;
    }
    pthread_mutex_lock(&p->mu);
    p->fn = fn;
    p->ctx = ctx;
    p->pending = p->parts - 1;
    p->generation++;
    pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
    fn(ctx, 0, p->parts);
    pthread_mutex_lock(&p->mu);
    while (p->pending > 0)
        pthread_cond_wait(&p->done, &p->mu);
    pthread_mutex_unlock(&p->mu);
}

void rg_pool_free(rg_pool *p)
{
    if (p->threads) {
        pthread_mutex_lock(&p->mu);
        p->quit = 1;
        pthread_cond_broadcast(&p->go);
        pthread_mutex_unlock(&p->mu);
        for (int k = 0; k < p->parts - 1; k++)
            pthread_join(p->threads[k], NULL);
        free(p->threads);
        p->threads = NULL;
    }
    pthread_mutex_destroy(&p->mu);
    pthread_cond_destroy(&p->go);
    pthread_cond_destroy(&p->done);
}

void rg_pool_slice(int n, int k, int parts, int align, int *lo, int *hi)
{
    long a = (long)n * k / parts, b = (long)n * (k + 1) / parts;
    a = (a + align - 1) / align * align;
    b = k == parts - 1 ? n : (b + align - 1) / align * align;
    *lo = (int)(a < n ? a : n);
    *hi = (int)(b < n ? b : n);
}

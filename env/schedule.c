/* Firing schedules: the list of segments, built and read (rocketgym/schedule.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rocketgym/error.h"
#include "rocketgym/schedule.h"

void rg_schedule_free(rg_schedule *s)
{
    if (!s)
        return;
    free(s->t);
    free(s->mask);
    s->t = NULL;
    s->mask = NULL;
    s->n = 0;
}

int rg_schedule_append(rg_schedule *s, double t, uint32_t mask)
{
    if (!(t >= 0) || !isfinite(t) || (s->n > 0 && !(t > s->t[s->n - 1])) || s->n >= RG_MAX_SEGMENTS)
        return RG_EINVAL;
    // Grow by doubling: capacity is the next power of two at or above n.
    int n = s->n;
    if ((n & (n - 1)) == 0) {
        size_t cap = n ? 2 * (size_t)n : 1;
        double *t2 = realloc(s->t, cap * sizeof *t2);
        if (!t2)
            return RG_ENOMEM;
        s->t = t2;
        uint32_t *m2 = realloc(s->mask, cap * sizeof *m2);
        if (!m2)
            return RG_ENOMEM;
        s->mask = m2;
    }
    s->t[n] = t;
    s->mask[n] = mask;
    s->n = n + 1;
    return RG_OK;
}

int rg_schedule_constant(rg_schedule *out, uint32_t mask)
{
    memset(out, 0, sizeof *out);
    return rg_schedule_append(out, 0.0, mask);
}

uint32_t rg_schedule_mask_at(const rg_schedule *s, int64_t k, double dt)
{
    // Segment i is in force from the first step at or after t[i] (to within 1e-9 of a step).
    double pos = (double)k + 1e-9;
    int lo = 0, hi = s->n - 1, found = -1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        if (s->t[mid] / dt <= pos) {
            found = mid;
            lo = mid + 1;
        } else {
            hi = mid - 1;
        }
    }
    return found < 0 ? 0u : s->mask[found];
}

/* Fuzzes the schedule loader (rg_schedule_parse) against two configs (takeoff: 5 engines,
 * paper: 3), and queries the masks of a schedule that loads. */
#include "fuzz_common.h"
#include "rocketgym/rocketgym.h"

static rg_model *models[2];

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    char err[RG_ERRLEN];
    if (rg_model_load("builtin:takeoff", &models[0], err, sizeof err) ||
        rg_model_load("builtin:paper", &models[1], err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        abort();
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = rg_fuzz_copy(data, size);
    for (int k = 0; k < 2; k++) {
        char err[RG_ERRLEN];
        rg_schedule s;
        err[0] = '\0';
        if (rg_schedule_parse(text, size, "fuzz-schedule.json", models[k], &s, err, sizeof err) == 0) {
            if (s.n < 1 || s.n > RG_MAX_SEGMENTS)
                abort();
            uint32_t all = (1u << rg_model_engine_count(models[k])) - 1u;
            for (int i = 0; i < s.n; i++)
                if ((s.mask[i] & ~all) || !(s.t[i] >= 0) || (i && !(s.t[i] > s.t[i - 1])))
                    abort();
            double dt = rg_model_dt(models[k]);
            for (long step = 0; step < 200; step++)
                if (rg_schedule_mask_at(&s, step, dt) & ~all)
                    abort();
            rg_schedule_free(&s);
        } else {
            rg_fuzz_check_error(err, "fuzz-schedule.json");
            if (s.n || s.t || s.mask)
                abort();
        }
    }
    free(text);
    return 0;
}

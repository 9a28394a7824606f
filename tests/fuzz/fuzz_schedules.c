/* Fuzzes the schedules.json loader (train's recorded open-loop schedules): rg_schedules_config
 * (the embedded config) and rg_policy_schedules, against that config and against
 * builtin:takeoff, as evaluate --schedule does. The loaders read files, so each input is written
 * to a private temporary file first. A file that loads replays a few steps. */
#include <unistd.h>

#include "fuzz_common.h"
#include "rocketgym/rocketgym.h"

static rg_model *takeoff;
static char path[256];

static void cleanup(void) { unlink(path); }

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    char err[RG_ERRLEN];
    if (rg_model_load("builtin:takeoff", &takeoff, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        abort();
    }
    const char *dir = getenv("TMPDIR");
    snprintf(path, sizeof path, "%s/rg-fuzz-schedules-XXXXXX", dir && *dir ? dir : "/tmp");
    int fd = mkstemp(path);
    if (fd < 0) {
        perror(path);
        abort();
    }
    close(fd);
    atexit(cleanup);
    return 0;
}

static void use_schedules(const rg_policy *p)
{
    const rg_model *m = rg_policy_model(p);
    rg_action_space space;
    if (rg_model_action_space(m, &space) != 0 || space.kind != RG_ACTION_DISCRETE)
        abort();
    int n = rg_obs_size(m), actions = space.count;
    float obs[64] = {0};
    uint64_t seed;
    double alt;
    int j = 0;
    while (rg_policy_schedule_record(p, j, &seed, &alt) == 0)
        j++;
    if (j < 1 || n > 64)
        abort();
    for (int32_t k = 0; k < 32; k++) {
        int32_t a = -1;
        if (rg_policy_act(p, obs, (uint64_t)k, k, &a) || a < 0 || a >= actions)
            abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f) != 0)
        abort();
    char err[RG_ERRLEN];
    rg_model *own = NULL;
    err[0] = '\0';
    if (rg_schedules_config(path, &own, err, sizeof err) != 0) {
        if (own)
            abort();
        rg_fuzz_check_error(err, path);
    }
    for (int k = 0; k < 2; k++) {
        const rg_model *m = k ? takeoff : own;
        rg_policy *p = NULL;
        if (!m)
            continue;
        err[0] = '\0';
        if (rg_policy_schedules(path, m, &p, err, sizeof err) == 0) {
            use_schedules(p);
            rg_policy_free(p);
        } else {
            if (p)
                abort();
            rg_fuzz_check_error(err, path);
        }
    }
    rg_model_free(own);
    return 0;
}

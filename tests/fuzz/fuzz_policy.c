/* Fuzzes the policy loader: rg_jparse (the same parse rg_policy_load does after reading the
 * file) and rg_policy_from_json, once for the model of the embedded config (rg_embedded_config,
 * as evaluate --policy builds it) and once against builtin:takeoff (evaluate --config). Kinds linear and tabular
 * (zlib + base64 table); a policy that loads chooses a few actions. */
#include "fuzz_common.h"
#include "policy_io.h"
#include "rocketgym/rocketgym.h"

static rg_model *takeoff;

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    char err[RG_ERRLEN];
    if (rg_model_load("builtin:takeoff", &takeoff, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        abort();
    }
    return 0;
}

static void use_policy(const rg_policy *p)
{
    const rg_model *m = rg_policy_model(p);
    rg_action_space space;
    if (rg_model_action_space(m, &space) != 0 || space.kind != RG_ACTION_DISCRETE)
        abort();
    int n = rg_obs_size(m), actions = space.count;
    float obs[64] = {0};
    if (!rg_policy_kind(p) || n > 64)
        abort();
    for (int32_t k = 0; k < 16; k++) {
        for (int i = 0; i < n; i++)
            obs[i] = (float)((k * 7 + i * 3) % 11 - 5) * 0.5f;
        int32_t a = -1;
        if (rg_policy_act(p, obs, 12345, k, &a) || a < 0 || a >= actions)
            abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > RG_MAX_POLICY_BYTES)
        return 0;
    char *text = rg_fuzz_copy(data, size);
    char err[RG_ERRLEN];
    rg_jctx ctx = {"fuzz-policy.json", err, sizeof err};
    cJSON *root = NULL;
    err[0] = '\0';
    if (rg_jparse(&ctx, text, size, &root) == 0) {
        for (int k = 0; k < 2; k++) {
            rg_policy *p = NULL;
            rg_model *own = NULL;
            err[0] = '\0';
            int rc = k ? RG_OK : rg_embedded_config(&ctx, root, NULL, &own);
            if (!rc)
                rc = rg_policy_from_json(&ctx, root, k ? takeoff : own, &p);
            if (rc == 0) {
                if (!p)
                    abort();
                use_policy(p);
                rg_policy_free(p);
            } else {
                if (p)
                    abort();
                rg_fuzz_check_error(err, "fuzz-policy.json");
            }
            rg_model_free(own);
        }
        cJSON_Delete(root);
    } else {
        if (root)
            abort();
        rg_fuzz_check_error(err, "fuzz-policy.json");
    }
    free(text);
    return 0;
}

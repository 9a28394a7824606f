/* Fuzzes train --resume: rg_train_resume on a run directory holding a mutated checkpoint. The
 * input is policy.json, a NUL byte, then progress.csv (no NUL: progress.csv is empty). Seeds are
 * real checkpoints of both agents (tests/fuzz/corpus/resume/). A resume that fails names a file
 * of the directory; one that succeeds holds settings rg_train_create_conf accepts too (the checkpoint
 * went through the same checks), and, when little of its budget is left, runs to the end. */
#include <unistd.h>

#include "fuzz_common.h"
#include "rocketgym/rocketgym.h"
#include "train_options.h"

static char dir[64];

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    snprintf(dir, sizeof dir, "/tmp/rg-fuzz-resume-XXXXXX");
    if (!mkdtemp(dir))
        abort();
    return 0;
}

static void put(const char *name, const uint8_t *data, size_t size)
{
    char path[128];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f))
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const uint8_t *nul = memchr(data, 0, size);
    size_t n1 = nul ? (size_t)(nul - data) : size;
    put("policy.json", data, n1);
    put("progress.csv", nul ? nul + 1 : data, nul ? size - n1 - 1 : 0);
    char err[RG_ERRLEN] = "";
    rg_trainer *t = NULL;
    if (rg_train_resume(dir, 1, NULL, &t, err, sizeof err)) {
        if (t)
            abort();
        // "DIR/policy.json: ...", "DIR/progress.csv: ..." or "DIR: ..."
        if (strncmp(err, dir, strlen(dir)) != 0 || !strstr(err, ": ")) {
            fprintf(stderr, "error message does not name the run directory: '%s'\n", err);
            abort();
        }
        return 0;
    }
    const rg_train_conf *o = rg_train_conf_of(t);
    rg_trainer *fresh = NULL;
    if (rg_train_create_conf(rg_train_model(t), o, &fresh, err, sizeof err)) {
        fprintf(stderr, "resume accepted settings that create refuses: %s\n", err);
        abort();
    }
    rg_train_free(fresh);
    // Runs to the end when that is quick (the checkpoint's own budget may be 10^12).
    if (o->episodes <= 3000 && o->eval_episodes <= 10 && rg_train_run(t, dir, NULL, NULL, err, sizeof err) && !err[0])
        abort();
    rg_train_free(t);
    return 0;
}

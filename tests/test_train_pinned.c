/* What train learns is pinned: for fixed settings and seed, the learned weights or table (with
 * the normalizer), the recorded schedules, the evaluation figures of summary.json and the rows
 * of progress.csv hash to the values today's trainer produced. A refactor of the trainer must
 * keep every one of them. (To re-pin after an intended change of what is learned, run the test
 * with RG_PRINT_PINS=1 and copy the printed values.) */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "testutil.h"

#define TRAIN RG_BIN_DIR "/train"

/* FNV-1a, 64 bits. */
static uint64_t fnv(const char *s, size_t n)
{
    uint64_t h = 1469598103934665603ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= (unsigned char)s[i];
        h *= 1099511628211ULL;
    }
    return h;
}

static char *read_in(const char *dir, const char *name, size_t *n)
{
    char path[1300];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *t = tu_read_file(path, n);
    if (!t)
        fail_msg("no file %s", path);
    return t;
}

/* Hash of the learned part of policy.json: the weights or table section, and the normalizer. */
static uint64_t learned_hash(const char *dir)
{
    char *t = read_in(dir, "policy.json", NULL);
    cJSON *doc = cJSON_Parse(t);
    free(t);
    if (!doc)
        fail_msg("%s/policy.json is not JSON", dir);
    cJSON *keep = cJSON_CreateArray();
    const char *const keys[] = {"linear", "tabular"};
    for (int k = 0; k < 2; k++) {
        cJSON *v = cJSON_GetObjectItemCaseSensitive(doc, keys[k]);
        if (v)
            cJSON_AddItemToArray(keep, cJSON_Duplicate(v, 1));
    }
    cJSON *n = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(doc, "trainer"), "normalizer");
    if (n)
        cJSON_AddItemToArray(keep, cJSON_Duplicate(n, 1));
    char *s = cJSON_PrintUnformatted(keep);
    uint64_t h = fnv(s, strlen(s));
    free(s);
    cJSON_Delete(keep);
    cJSON_Delete(doc);
    return h;
}

static uint64_t file_hash(const char *dir, const char *name)
{
    size_t n;
    char *t = read_in(dir, name, &n);
    uint64_t h = fnv(t, n);
    free(t);
    return h;
}

/* Hash of progress.csv's rows (the header line, which names columns, is not part of it). */
static uint64_t rows_hash(const char *dir)
{
    size_t n;
    char *t = read_in(dir, "progress.csv", &n);
    const char *body = strchr(t, '\n');
    if (!body)
        fail_msg("%s/progress.csv has no header line", dir);
    body++;
    uint64_t h = fnv(body, n - (size_t)(body - t));
    free(t);
    return h;
}

typedef struct pin {
    const char *agent, *set;
    uint64_t learned, schedules, summary, rows;
} pin;

static void check_pin(const pin *p)
{
    char tmp[1024], dir[1200], capture[1200];
    tu_tmpdir(tmp, sizeof tmp, "pinned");
    snprintf(dir, sizeof dir, "%s/run", tmp);
    snprintf(capture, sizeof capture, "%s/tool", tmp);
    const char *args[] = {"--agent",         p->agent, "--episodes", "3000", "--eval-every", "700",
                          "--eval-episodes", "25",     "--seed",     "1234", "--out",        dir,
                          "--quiet",         p->set,   NULL};
    tu_result r = tu_run(TRAIN, args, capture);
    if (r.status != 0)
        fail_msg("train exited %d: %s", r.status, r.err);
    tu_result_free(&r);
    pin got = {
        p->agent,      p->set, learned_hash(dir), file_hash(dir, "schedules.json"), file_hash(dir, "summary.json"),
        rows_hash(dir)};
    if (getenv("RG_PRINT_PINS"))
        fprintf(stderr,
                "{\"%s\", %s%s%s, 0x%016" PRIx64 "ULL, 0x%016" PRIx64 "ULL, 0x%016" PRIx64 "ULL, 0x%016" PRIx64
                "ULL},\n",
                p->agent, p->set ? "\"" : "", p->set ? p->set : "NULL", p->set ? "\"" : "", got.learned, got.schedules,
                got.summary, got.rows);
    TU_CHECK(got.learned == p->learned, "%s %s: the learned weights or table changed", p->agent, p->set ? p->set : "");
    TU_CHECK(got.schedules == p->schedules, "%s %s: schedules.json changed", p->agent, p->set ? p->set : "");
    TU_CHECK(got.summary == p->summary, "%s %s: summary.json changed", p->agent, p->set ? p->set : "");
    TU_CHECK(got.rows == p->rows, "%s %s: the rows of progress.csv changed", p->agent, p->set ? p->set : "");
    tu_remove_tree(tmp);
}

static const pin PINS[] = {
    {"linear", NULL, 0xc2023b492199418eULL, 0x0c78e9494d18a53bULL, 0x167212be071933bbULL, 0x2e68dd87e53fdaf0ULL},
    {"tabular", NULL, 0x027718c89a4c3b18ULL, 0xa99299c847bfa5a1ULL, 0x4b72d3cc2a276158ULL, 0xfdba1baee1fd04dbULL},
    {"tabular", "--set=method=sarsa", 0x5127da480ba4c151ULL, 0x782336b40d246c70ULL, 0x123747353326524eULL,
     0x7d20ea1f22c77346ULL},
    {"tabular", "--set=method=mc", 0x331119a884c0456dULL, 0x960041952122917fULL, 0x39ec26f9f69f0672ULL,
     0x180c272b3e566be5ULL},
};

static void train_learns_the_pinned_weights_schedules_and_figures_linear(void **state)
{
    (void)state;
    check_pin(&PINS[0]);
}

static void train_learns_the_pinned_table_schedules_and_figures_tabular_q(void **state)
{
    (void)state;
    check_pin(&PINS[1]);
}

static void train_learns_the_pinned_table_schedules_and_figures_tabular_sarsa(void **state)
{
    (void)state;
    check_pin(&PINS[2]);
}

static void train_learns_the_pinned_table_schedules_and_figures_tabular_mc(void **state)
{
    (void)state;
    check_pin(&PINS[3]);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(train_learns_the_pinned_weights_schedules_and_figures_linear),
    cmocka_unit_test(train_learns_the_pinned_table_schedules_and_figures_tabular_q),
    cmocka_unit_test(train_learns_the_pinned_table_schedules_and_figures_tabular_sarsa),
    cmocka_unit_test(train_learns_the_pinned_table_schedules_and_figures_tabular_mc),
};

RG_TEST_MAIN(tests)

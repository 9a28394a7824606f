/* The simulate tool end to end: CSV rows and header, gzip, --json, schedules, and exit status 2
 * with no output file for every config, schedule and usage error. */
#include <math.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>
#include <zlib.h>

#include "data/config_error_cases.h"
#include "rocketgym/rocketgym.h"
#include "situation.h"
#include "testutil.h"

#define SIMULATE RG_BIN_DIR "/simulate"
#define STATE_HEADER "t,x,y,z,vx,vy,vz,psi,theta,phi,dpsi,dtheta,dphi"
#define FULL_HEADER STATE_HEADER ",ax,ay,az,ddpsi,ddtheta,ddphi,engines"

/* ---- helpers ---- */

/* Runs simulate with args (NULL-terminated, without argv[0]); stdout and stderr go through files
 * beside dir (not in it, so that its entries can be counted). */
static tu_result simulate(const char *dir, const char *const *args)
{
    char capture[2500];
    snprintf(capture, sizeof capture, "%s/../%s", dir, strrchr(dir, '/') + 1);
    return tu_run(SIMULATE, args, capture);
}

/* A parsed CSV: rows of numbers (the engines column kept as text). */
typedef struct csv {
    char *header;
    int rows;
    double (*v)[19];
    char (*engines)[64];
} csv;

static void csv_free(csv *c)
{
    free(c->header);
    free(c->v);
    free(c->engines);
}

static csv parse_csv(const char *text)
{
    csv c = {NULL, 0, NULL, NULL};
    const char *nl = strchr(text, '\n');
    assert_non_null(nl);
    size_t hl = (size_t)(nl - text);
    c.header = malloc(hl + 1);
    memcpy(c.header, text, hl);
    c.header[hl] = '\0';
    int cap = 0;
    for (const char *p = nl + 1; *p;) {
        const char *end = strchr(p, '\n');
        if (!end)
            fail_msg("row %d does not end in a newline", c.rows + 1);
        if (c.rows == cap) {
            cap = cap ? 2 * cap : 256;
            c.v = realloc(c.v, (size_t)cap * sizeof *c.v);
            c.engines = realloc(c.engines, (size_t)cap * sizeof *c.engines);
        }
        const char *q = p;
        for (int j = 0; j < 19; j++) {
            char *e;
            c.v[c.rows][j] = strtod(q, &e);
            if (e == q || *e != ',')
                fail_msg("row %d field %d is not a number followed by a comma", c.rows + 1, j + 1);
            q = e + 1;
        }
        size_t el = (size_t)(end - q);
        if (el == 0 || el >= sizeof c.engines[0] || memchr(q, ',', el))
            fail_msg("row %d: bad engines field", c.rows + 1);
        memcpy(c.engines[c.rows], q, el);
        c.engines[c.rows][el] = '\0';
        c.rows++;
        p = end + 1;
    }
    return c;
}

static csv read_csv(const char *path)
{
    char *text = tu_read_file(path, NULL);
    if (!text)
        fail_msg("no output file %s", path);
    csv c = parse_csv(text);
    free(text);
    return c;
}

/* The library's own flight of builtin:paper's nominal rocket under schedule. */
static rg_sim_result library_flight(const rg_schedule *s)
{
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    if (rg_model_load("builtin:paper", &m, err, sizeof err))
        fail_msg("%s", err);
    rg_params p;
    rg_task task;
    rg_sim_opts o;
    rg_sim_result r;
    rg_model_nominal(m, &p, &task);
    rg_sim_opts_from_model(m, &task, &o);
    assert_int_equal(rg_simulate(&p, &o, s, NULL, NULL, &r), 0);
    rg_model_free(m);
    return r;
}

static void assert_state_close(const double *got, const double *want, const char *what)
{
    for (int j = 0; j < RG_NSTATE; j++)
        if (fabs(got[j] - want[j]) > 1e-9 * fmax(1.0, fabs(want[j])))
            fail_msg("%s: %s = %.15g, the library gives %.15g", what, rg_state_name(j), got[j], want[j]);
}

/* ---- situations and CSV ---- */

static void check_situation(int n)
{
    static const char *const names[] = {"M1D+T1+T2", "M1D", "M1D+T1", "M1D+T2"};
    char dir[1024], out[1200], num[8];
    tu_tmpdir(dir, sizeof dir, "simulate");
    snprintf(out, sizeof out, "%s/s%d.csv", dir, n);
    snprintf(num, sizeof num, "%d", n);
    const char *args[] = {"--situation", num, "--out", out, "--json", NULL};
    tu_result r = simulate(dir, args);
    if (r.status != 0)
        fail_msg("situation %d: exit %d: %s", n, r.status, r.err);
    cJSON *j = cJSON_Parse(r.out);
    assert_non_null(j);
    const char *event = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(j, "failure"));
    assert_non_null(event);
    double steps = cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(j, "steps"));
    double end_time = cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(j, "end_time"));
    csv c = read_csv(out);
    assert_true(strncmp(c.header, STATE_HEADER, strlen(STATE_HEADER)) == 0);
    assert_string_equal(c.header, FULL_HEADER);
    int want = strcmp(event, "none") == 0 ? 151 : (int)lround(end_time / 0.1) + 1;
    if (c.rows != want || c.rows != (int)steps + 1)
        fail_msg("situation %d: %d rows, expected %d (event %s, %g steps)", n, c.rows, want, event, steps);
    for (int k = 0; k < c.rows; k++) {
        assert_true(fabs(c.v[k][0] - 0.1 * k) < 1e-9);
        assert_string_equal(c.engines[k], names[n - 1]);
    }
    assert_true(fabs(c.v[c.rows - 1][0] - end_time) < 1e-9);
    // The last row is the final state, and both are the library's flight.
    const cJSON *fs = cJSON_GetObjectItemCaseSensitive(j, "final_state");
    double final[RG_NSTATE];
    for (int i = 0; i < RG_NSTATE; i++)
        final[i] = cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(fs, rg_state_name(i)));
    assert_state_close(&c.v[c.rows - 1][1], final, "last CSV row vs --json final_state");
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    uint32_t mask;
    assert_int_equal(rg_model_load("builtin:paper", &m, err, sizeof err), 0);
    assert_int_equal(rg_situation_mask(m, n, &mask, err, sizeof err), 0);
    rg_model_free(m);
    rg_schedule s;
    assert_int_equal(rg_schedule_constant(&s, mask), 0);
    rg_sim_result lib = library_flight(&s);
    rg_schedule_free(&s);
    assert_state_close(final, lib.final_state, "--json final_state");
    assert_int_equal(tu_dir_entries(dir), 1); // no temporary file left beside the output
    csv_free(&c);
    cJSON_Delete(j);
    tu_result_free(&r);
    tu_remove_tree(dir);
}

static void simulate_situation_1_writes_a_row_per_step(void **state)
{
    (void)state;
    check_situation(1);
}

static void simulate_situation_2_writes_a_row_per_step(void **state)
{
    (void)state;
    check_situation(2);
}

static void simulate_situation_3_writes_a_row_per_step(void **state)
{
    (void)state;
    check_situation(3);
}

static void simulate_situation_4_writes_a_row_per_step(void **state)
{
    (void)state;
    check_situation(4);
}

static void simulate_gz_output_is_gzip_of_the_same_csv(void **state)
{
    (void)state;
    char dir[1024], plain[1200], gz[1200];
    tu_tmpdir(dir, sizeof dir, "simulate");
    snprintf(plain, sizeof plain, "%s/a.csv", dir);
    snprintf(gz, sizeof gz, "%s/a.csv.gz", dir);
    const char *a1[] = {"--situation", "1", "--out", plain, NULL};
    const char *a2[] = {"--situation", "1", "--out", gz, NULL};
    tu_result r1 = simulate(dir, a1), r2 = simulate(dir, a2);
    assert_int_equal(r1.status, 0);
    assert_int_equal(r2.status, 0);
    size_t np, nz;
    char *tp = tu_read_file(plain, &np), *tz = tu_read_file(gz, &nz);
    assert_non_null(tp);
    assert_non_null(tz);
    assert_true(nz > 18 && (unsigned char)tz[0] == 0x1f && (unsigned char)tz[1] == 0x8b && tz[2] == 8);
    assert_true(nz < np);
    gzFile g = gzopen(gz, "rb");
    assert_non_null(g);
    char *dec = malloc(np + 2);
    int got = gzread(g, dec, (unsigned)(np + 1));
    assert_int_equal(gzclose(g), Z_OK);
    assert_int_equal(got, (int)np);
    assert_memory_equal(dec, tp, np);
    free(dec);
    free(tp);
    free(tz);
    tu_result_free(&r1);
    tu_result_free(&r2);
    tu_remove_tree(dir);
}

static void simulate_json_prints_the_documented_keys(void **state)
{
    (void)state;
    char dir[1024];
    tu_tmpdir(dir, sizeof dir, "simulate");
    const char *args[] = {"--situation", "2", "--json", NULL};
    tu_result r = simulate(dir, args);
    assert_int_equal(r.status, 0);
    // One line, one JSON object.
    char *nl = strchr(r.out, '\n');
    assert_non_null(nl);
    assert_int_equal(nl[1], '\0');
    cJSON *j = cJSON_Parse(r.out);
    assert_non_null(j);
    static const char *const keys[] = {"steps", "max_altitude", "failure", "end_time", "final_state"};
    int i = 0;
    for (const cJSON *c = j->child; c; c = c->next, i++) {
        assert_true(i < 5);
        assert_string_equal(c->string, keys[i]);
    }
    assert_int_equal(i, 5);
    assert_true(cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(j, "steps")) == 150);
    assert_string_equal(cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(j, "failure")), "none");
    assert_true(cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(j, "end_time")) == 15);
    assert_true(cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(j, "max_altitude")) == 0); // it sinks
    const cJSON *fs = cJSON_GetObjectItemCaseSensitive(j, "final_state");
    assert_true(cJSON_IsObject(fs));
    i = 0;
    for (const cJSON *c = fs->child; c; c = c->next, i++) {
        assert_true(i < RG_NSTATE);
        assert_string_equal(c->string, rg_state_name(i));
        assert_true(cJSON_IsNumber(c));
    }
    assert_int_equal(i, RG_NSTATE);
    // Situation 2: X follows the Euler closed form a dt^2 n (n - 1) / 2 with n = 150.
    double a = 22000.0 / 2513.74 - 9.81;
    double x = cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(fs, "x"));
    assert_true(fabs(x - a * 0.01 * 150 * 149 / 2) < 1e-9 * fabs(x));
    cJSON_Delete(j);
    tu_result_free(&r);
    assert_int_equal(tu_dir_entries(dir), 0);
    tu_remove_tree(dir);
}

static void simulate_help_and_version_exit_0(void **state)
{
    (void)state;
    char dir[1024];
    tu_tmpdir(dir, sizeof dir, "simulate");
    const char *h[] = {"--help", NULL}, *v[] = {"--version", NULL};
    tu_result r = simulate(dir, h);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "Usage: simulate"));
    assert_non_null(strstr(r.out, FULL_HEADER));
    tu_result_free(&r);
    r = simulate(dir, v);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "simulate (rocketgym) " RG_VERSION_STRING "\n");
    tu_result_free(&r);
    tu_remove_tree(dir);
}

static void simulate_engines_list_flies_like_the_situation(void **state)
{
    (void)state;
    char dir[1024], a[1200], b[1200];
    tu_tmpdir(dir, sizeof dir, "simulate");
    snprintf(a, sizeof a, "%s/a.csv", dir);
    snprintf(b, sizeof b, "%s/b.csv", dir);
    const char *a1[] = {"--situation", "3", "--out", a, NULL};
    const char *a2[] = {"--engines", "T1", "--out", b, NULL}; // M1D is always on
    tu_result r1 = simulate(dir, a1), r2 = simulate(dir, a2);
    assert_int_equal(r1.status, 0);
    assert_int_equal(r2.status, 0);
    char *ta = tu_read_file(a, NULL), *tb = tu_read_file(b, NULL);
    assert_non_null(ta);
    assert_non_null(tb);
    assert_string_equal(ta, tb);
    free(ta);
    free(tb);
    tu_result_free(&r1);
    tu_result_free(&r2);
    tu_remove_tree(dir);
}

static void simulate_options_override_dt_duration_and_integrator(void **state)
{
    (void)state;
    char dir[1024], out[1200];
    tu_tmpdir(dir, sizeof dir, "simulate");
    snprintf(out, sizeof out, "%s/o.csv", dir);
    const char *args[] = {"--situation",  "2",   "--dt",  "0.05", "--duration", "2",
                          "--integrator", "rk4", "--out", out,    NULL};
    tu_result r = simulate(dir, args);
    assert_int_equal(r.status, 0);
    csv c = read_csv(out);
    assert_int_equal(c.rows, 41);
    double a = 22000.0 / 2513.74 - 9.81;
    for (int k = 0; k < c.rows; k++) {
        double t = 0.05 * k;
        assert_true(fabs(c.v[k][0] - t) < 1e-12);
        assert_true(fabs(c.v[k][1] - 0.5 * a * t * t) < 1e-9); // rk4 is exact for constant acceleration
        assert_true(fabs(c.v[k][13] - a) < 1e-9);              // ax column
    }
    csv_free(&c);
    tu_result_free(&r);
    tu_remove_tree(dir);
}

static void simulate_stops_rows_at_an_event(void **state)
{
    (void)state;
    // Tossed up at 5 m/s from the pad with thrust below weight: crashes back near t = 9.45 s.
    config_error_case toss = {"toss", "\"x\": 0,=>\"vx\": 5,", ""};
    char *text, dir[1024], cfg[1200], out[1200];
    size_t n;
    assert_int_equal(config_error_text(&toss, &text, &n), CONFIG_TEXT);
    char *g = strstr(text, "\"ground\": false");
    assert_non_null(g);
    memcpy(g, "\"ground\": true ", 15);
    tu_tmpdir(dir, sizeof dir, "simulate");
    snprintf(cfg, sizeof cfg, "%s/toss.json", dir);
    snprintf(out, sizeof out, "%s/toss.csv", dir);
    tu_write_file(cfg, text, n);
    free(text);
    const char *args[] = {"--config", cfg, "--situation", "2", "--out", out, "--json", NULL};
    tu_result r = simulate(dir, args);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "crash"));
    cJSON *j = cJSON_Parse(r.out);
    assert_non_null(j);
    assert_string_equal(cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(j, "failure")), "crash");
    double te = cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(j, "end_time"));
    assert_true(te > 9 && te < 10);
    csv c = read_csv(out);
    assert_int_equal(c.rows, (int)lround(te / 0.1) + 1);
    assert_true(fabs(c.v[c.rows - 1][0] - te) < 1e-9);
    assert_true(c.v[c.rows - 1][1] <= 0 && c.v[c.rows - 2][1] > 0);
    csv_free(&c);
    cJSON_Delete(j);
    tu_result_free(&r);
    tu_remove_tree(dir);
}

/* ---- schedules ---- */

static void simulate_schedule_with_two_segments_switches_engines(void **state)
{
    (void)state;
    static const char sched[] = "{\"segments\": [{\"t\": 0.0, \"engines\": [\"M1D\"]},"
                                " {\"t\": 5.0, \"engines\": [\"M1D\", \"T1\"]}]}";
    char dir[1024], sp[1200], out[1200];
    tu_tmpdir(dir, sizeof dir, "simulate");
    snprintf(sp, sizeof sp, "%s/sched.json", dir);
    snprintf(out, sizeof out, "%s/sched.csv", dir);
    tu_write_file(sp, sched, strlen(sched));
    const char *args[] = {"--schedule", sp, "--out", out, NULL};
    tu_result r = simulate(dir, args);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    csv c = read_csv(out);
    assert_int_equal(c.rows, 151);
    for (int k = 0; k < c.rows; k++) {
        assert_string_equal(c.engines[k], k < 50 ? "M1D" : "M1D+T1");
        // vy, dpsi: zero until T1 has fired for one step (row 50 is the state at t = 5 s).
        if (k <= 50)
            assert_true(c.v[k][5] == 0.0 && c.v[k][10] == 0.0 && c.v[k][2] == 0.0 && c.v[k][7] == 0.0);
        else
            assert_true(c.v[k][5] != 0.0 && c.v[k][10] != 0.0);
        assert_true(c.v[k][3] == 0.0 && c.v[k][8] == 0.0); // z, theta: never
    }
    // The same flight through the library.
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    rg_schedule s;
    assert_int_equal(rg_model_load("builtin:paper", &m, err, sizeof err), 0);
    if (rg_schedule_parse(sched, strlen(sched), "sched", m, &s, err, sizeof err))
        fail_msg("%s", err);
    rg_model_free(m);
    assert_int_equal(s.n, 2);
    rg_sim_result lib = library_flight(&s);
    rg_schedule_free(&s);
    assert_state_close(&c.v[150][1], lib.final_state, "last CSV row");
    csv_free(&c);
    tu_result_free(&r);
    tu_remove_tree(dir);
}

typedef struct schedule_case {
    const char *name;
    const char *json; // NULL: the schedule path does not exist
    const char *expected;
} schedule_case;

static const schedule_case schedule_cases[] = {
    {"unknown_engine",
     "{\"segments\": [{\"t\": 0, \"engines\": [\"M1D\"]}, {\"t\": 1, \"engines\": [\"M1D\", \"T9\"]}]}",
     "segments[1].engines[1]: unknown engine 'T9'"},
    {"times_go_backwards", "{\"segments\": [{\"t\": 2, \"engines\": [\"M1D\"]}, {\"t\": 1, \"engines\": [\"T1\"]}]}",
     "segments[1].t: times must increase"},
    {"times_repeat", "{\"segments\": [{\"t\": 1, \"engines\": [\"M1D\"]}, {\"t\": 1, \"engines\": [\"T1\"]}]}",
     "segments[1].t: times must increase"},
    {"negative_time", "{\"segments\": [{\"t\": -1, \"engines\": [\"M1D\"]}]}", "segments[0].t: must not be negative"},
    {"engine_not_a_string", "{\"segments\": [{\"t\": 0, \"engines\": [1]}]}",
     "segments[0].engines[0]: expected an engine name"},
    {"missing_engines", "{\"segments\": [{\"t\": 0}]}", "segments[0].engines: missing required key"},
    {"unknown_segment_key", "{\"segments\": [{\"t\": 0, \"engines\": [], \"when\": 1}]}",
     "segments[0].when: unknown key"},
    {"no_segments", "{\"segments\": []}", "segments: needs at least one segment"},
    {"missing_segments", "{\"description\": \"x\"}", "segments: missing required key"},
    {"malformed", "{\"segments\": [", "line 1 column"},
    {"missing_file", NULL, "cannot open"},
};

static void simulate_schedule_errors_exit_2_without_output(void **state)
{
    (void)state;
    int bad = 0;
    for (size_t i = 0; i < sizeof schedule_cases / sizeof schedule_cases[0]; i++) {
        const schedule_case *sc = &schedule_cases[i];
        char dir[1024], sp[1200], out[1200], want[1600];
        tu_tmpdir(dir, sizeof dir, "simulate");
        snprintf(sp, sizeof sp, "%s/%s.json", dir, sc->name);
        snprintf(out, sizeof out, "%s/out.csv", dir);
        if (sc->json)
            tu_write_file(sp, sc->json, strlen(sc->json));
        const char *args[] = {"--schedule", sp, "--out", out, NULL};
        tu_result r = simulate(dir, args);
        snprintf(want, sizeof want, "simulate: %s: %s", sp, sc->expected);
        if (r.status != 2 || strncmp(r.err, want, strlen(want)) != 0 || tu_dir_entries(dir) != (sc->json ? 1 : 0)) {
            print_error("schedule case %s: exit %d, %d files, stderr\n  %s\nexpected exit 2, no output, and\n  %s\n",
                        sc->name, r.status, tu_dir_entries(dir), r.err, want);
            bad++;
        }
        tu_result_free(&r);
        tu_remove_tree(dir);
    }
    if (bad)
        fail_msg("%d schedule error cases failed", bad);
}

/* ---- config errors ---- */

static void simulate_config_errors_exit_2_without_output(void **state)
{
    (void)state;
    int bad = 0;
    char dir[1024];
    tu_tmpdir(dir, sizeof dir, "simulate");
    for (int i = 0; i < CONFIG_ERROR_CASE_COUNT; i++) {
        const config_error_case *c = &config_error_cases[i];
        char sub[1200], path[1400], out[1400], want[2000];
        char *text;
        size_t n;
        snprintf(sub, sizeof sub, "%s/%s", dir, c->name);
        assert_int_equal(mkdir(sub, 0777), 0);
        int kind = config_error_text(c, &text, &n);
        assert_true(kind != CONFIG_BAD_CASE);
        snprintf(path, sizeof path, "%s/%s", sub, kind == CONFIG_DIR ? "config.d" : "config.json");
        if (kind == CONFIG_DIR)
            assert_int_equal(mkdir(path, 0777), 0);
        else if (kind == CONFIG_TEXT)
            tu_write_file(path, text, n);
        free(text);
        snprintf(out, sizeof out, "%s/out.csv", sub);
        const char *args[] = {"--config", path, "--situation", "2", "--out", out, NULL};
        tu_result r = simulate(sub, args);
        snprintf(want, sizeof want, "simulate: %s: %s", path, c->expected);
        char *nl = strchr(r.err, '\n');
        int one_line = nl && nl[1] == '\0';
        int files = tu_dir_entries(sub);
        if (r.status != 2 || !one_line || strncmp(r.err, want, strlen(want)) != 0 ||
            files != (kind == CONFIG_MISSING ? 0 : 1) || r.out[0]) {
            print_error("config case %s: exit %d, %d files, stderr\n  %s\nexpected exit 2, no output, and one line\n"
                        "  %s\n",
                        c->name, r.status, files, r.err, want);
            bad++;
        }
        tu_result_free(&r);
        tu_remove_tree(sub);
    }
    tu_remove_tree(dir);
    if (bad)
        fail_msg("%d of %d config error cases failed at tool level", bad, CONFIG_ERROR_CASE_COUNT);
}

/* ---- usage errors ---- */

static void simulate_usage_errors_exit_2_without_output(void **state)
{
    (void)state;
    static const char *const cases[][8] = {
        {"--bogus", NULL},
        {"--situation", NULL},
        {"--situation", "2", "--out", NULL},
        {"--situation", "5", NULL},
        {"--situation", "0", NULL},
        {"--situation", "two", NULL},
        {"--situation", "2x", NULL},
        {NULL},
        {"--situation", "1", "--engines", "M1D", NULL},
        {"--situation", "2", "stray", NULL},
        {"--situation", "2", "--integrator", "midpoint", NULL},
        {"--situation", "2", "--dt", "0", NULL},
        {"--situation", "2", "--dt", "nan", NULL},
        {"--situation", "2", "--duration", "-1", NULL},
        {"--situation", "2", "--substeps", "0", NULL},
        {"--engines", "M1D,T9", NULL},
        {"--config", "builtin:nonesuch", "--situation", "2", NULL},
        {"--situation", "2", "--dt", "1e-9", "--duration", "1000", NULL},
    };
    int bad = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char dir[1024], out[1200];
        tu_tmpdir(dir, sizeof dir, "simulate");
        snprintf(out, sizeof out, "%s/out.csv", dir);
        const char *args[16] = {"--out", out};
        int n = 2;
        for (int k = 0; cases[i][k]; k++)
            args[n++] = cases[i][k];
        args[n] = NULL;
        tu_result r = simulate(dir, args);
        if (r.status != 2 || strncmp(r.err, "simulate: ", 10) != 0 || tu_dir_entries(dir) != 0) {
            print_error("usage case %zu (%s %s ...): exit %d, %d files, stderr: %s\n", i,
                        cases[i][0] ? cases[i][0] : "", cases[i][0] && cases[i][1] ? cases[i][1] : "", r.status,
                        tu_dir_entries(dir), r.err);
            bad++;
        }
        tu_result_free(&r);
        tu_remove_tree(dir);
    }
    if (bad)
        fail_msg("%d usage error cases failed", bad);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(simulate_situation_1_writes_a_row_per_step),
    cmocka_unit_test(simulate_situation_2_writes_a_row_per_step),
    cmocka_unit_test(simulate_situation_3_writes_a_row_per_step),
    cmocka_unit_test(simulate_situation_4_writes_a_row_per_step),
    cmocka_unit_test(simulate_gz_output_is_gzip_of_the_same_csv),
    cmocka_unit_test(simulate_json_prints_the_documented_keys),
    cmocka_unit_test(simulate_help_and_version_exit_0),
    cmocka_unit_test(simulate_engines_list_flies_like_the_situation),
    cmocka_unit_test(simulate_options_override_dt_duration_and_integrator),
    cmocka_unit_test(simulate_stops_rows_at_an_event),
    cmocka_unit_test(simulate_schedule_with_two_segments_switches_engines),
    cmocka_unit_test(simulate_schedule_errors_exit_2_without_output),
    cmocka_unit_test(simulate_config_errors_exit_2_without_output),
    cmocka_unit_test(simulate_usage_errors_exit_2_without_output),
};

RG_TEST_MAIN(tests)

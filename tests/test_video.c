/* evaluate --video end to end: the GIF decodes (giflib's reader), holds one frame per step plus
 * the reset, has the asked size, and its frames are the rendered states; bad --video arguments
 * exit 2 without output. And bench --render's report. */
#include <gif_lib.h>
#include <stdlib.h>

#include "rocketgym/agents.h"
#include "rocketgym/render.h"
#include "testutil.h"

#define EVALUATE RG_BIN_DIR "/evaluate"
#define SIZE 96
#define MAX_OBS 64

static tu_result evaluate(const char *dir, const char *const *args)
{
    char capture[2500];
    snprintf(capture, sizeof capture, "%s/../%s", dir, strrchr(dir, '/') + 1);
    return tu_run(EVALUATE, args, capture);
}

/* Flies the episode seeded key under p in m; writes its first and last frames, returns its steps. */
static int fly_policy(const rg_model *m, const rg_policy *p, uint64_t key, uint8_t *first, uint8_t *last)
{
    char err[RG_ERRLEN];
    rg_env *env = tu_make_env(m);
    float obs[MAX_OBS];
    uint8_t te = 0, tr = 0;
    assert_int_equal(rg_env_reset(env, key, obs, NULL), RG_OK);
    assert_int_equal(rg_render_env(env, first, SIZE, SIZE, err, sizeof err), RG_OK);
    int k = 0;
    for (; !te && !tr; k++)
        assert_int_equal(tu_step(env, tu_act(p, obs, key, k), obs, NULL, &te, &tr, NULL), RG_OK);
    assert_int_equal(rg_render_env(env, last, SIZE, SIZE, err, sizeof err), RG_OK);
    rg_env_free(env);
    return k;
}

/* Flies evaluate's first episode (seed 0) of baseline in builtin:takeoff. */
static int fly(const char *baseline, uint8_t *first, uint8_t *last)
{
    rg_model *m = tu_load_model("builtin:takeoff");
    rg_policy *p;
    char err[RG_ERRLEN];
    assert_int_equal(rg_policy_baseline(m, baseline, &p, err, sizeof err), RG_OK);
    int steps = fly_policy(m, p, rg_eval_seed(0, 0), first, last);
    rg_policy_free(p);
    rg_model_free(m);
    return steps;
}

/* Counts the pixels of GIF frame k that differ from rgb: all of them into *differ, and those whose
 * rendered colour is one of the renderer's solid colours into *solid_differ. */
static void compare(const GifFileType *g, int k, const uint8_t *rgb, int *differ, int *solid_differ)
{
    const SavedImage *im = &g->SavedImages[k];
    const ColorMapObject *map = im->ImageDesc.ColorMap ? im->ImageDesc.ColorMap : g->SColorMap;
    *differ = *solid_differ = 0;
    for (int i = 0; i < SIZE * SIZE; i++) {
        GifColorType c = map->Colors[im->RasterBits[i]];
        if (c.Red == rgb[3 * i] && c.Green == rgb[3 * i + 1] && c.Blue == rgb[3 * i + 2])
            continue;
        ++*differ;
        for (int s = 0; s < RG_COLOUR_COUNT; s++) {
            uint8_t solid[3];
            rg_render_colour(s, solid);
            *solid_differ += memcmp(solid, rgb + 3 * i, 3) == 0;
        }
    }
}

/* Checks that the GIF at path decodes into steps + 1 frames of SIZE x SIZE, the first and last
 * of them the rendered first and last states. */
static void check_gif(const char *path, int steps, const uint8_t *first, const uint8_t *last)
{
    int code = 0;
    GifFileType *g = DGifOpenFileName(path, &code);
    TU_CHECK(g != NULL, "%s does not open as a GIF: %d", path, code);
    TU_CHECK(DGifSlurp(g) == GIF_OK, "%s does not decode: %d", path, g->Error);
    TU_CHECK(g->SWidth == SIZE && g->SHeight == SIZE, "%s is %dx%d", path, g->SWidth, g->SHeight);
    TU_CHECK(g->ImageCount == steps + 1, "%s: %d frames for %d steps", path, g->ImageCount, steps);
    for (int k = 0; k < g->ImageCount; k++)
        TU_CHECK(g->SavedImages[k].ImageDesc.Width == SIZE && g->SavedImages[k].ImageDesc.Height == SIZE,
                 "frame %d has another size", k);
    // The renderer's solid colours are in the palette: only blended edges may change.
    int d0, s0, d1, s1, dx, sx;
    compare(g, 0, first, &d0, &s0);
    compare(g, g->ImageCount - 1, last, &d1, &s1);
    compare(g, 0, last, &dx, &sx);
    TU_CHECK(s0 == 0 && s1 == 0, "%d and %d solid pixels of the first and last frames changed colour", s0, s1);
    TU_CHECK(sx > 100, "the first frame looks like the last (%d solid pixels differ)", sx);
    DGifCloseFile(g, &code);
}

static void evaluate_video_gif_decodes_with_steps_plus_one_frames_of_the_rendered_states(void **state)
{
    (void)state;
    const char *baselines[2] = {"pd", "idle"}; // truncated at the horizon, and (seed 0) a failure
    for (int b = 0; b < 2; b++) {
        char dir[2048], path[2100];
        tu_tmpdir(dir, sizeof dir, "video");
        snprintf(path, sizeof path, "%s/flight.gif", dir);
        const char *args[] = {"--baseline", baselines[b],   "--episodes", "2", "--video",
                              path,         "--video-size", "96",         NULL};
        tu_result r = evaluate(dir, args);
        TU_CHECK(r.status == 0, "evaluate exited %d: %s", r.status, r.err);
        tu_result_free(&r);
        uint8_t *first = malloc(SIZE * SIZE * 3), *last = malloc(SIZE * SIZE * 3);
        int steps = fly(baselines[b], first, last);
        check_gif(path, steps, first, last);
        free(first);
        free(last);
        TU_CHECK(tu_dir_entries(dir) == 1, "evaluate left more than the GIF in %s", dir);
        tu_remove_tree(dir);
    }
}

static void evaluate_video_of_schedules_is_the_first_recorded_flight_on_its_own_seed(void **state)
{
    (void)state;
    char dir[2048], run[2100], sched[2200], path[2100];
    tu_tmpdir(dir, sizeof dir, "video-sched");
    snprintf(run, sizeof run, "%s/run", dir);
    snprintf(sched, sizeof sched, "%s/schedules.json", run);
    snprintf(path, sizeof path, "%s/flight.gif", dir);
    const char *targs[] = {"--episodes", "600", "--eval-episodes", "5", "--out", run, "--quiet", NULL};
    char capture[2200];
    snprintf(capture, sizeof capture, "%s/train", dir);
    tu_result r = tu_run(RG_BIN_DIR "/train", targs, capture);
    TU_CHECK(r.status == 0, "train exited %d: %s", r.status, r.err);
    tu_result_free(&r);
    const char *args[] = {"--schedule", sched, "--episodes", "2", "--video", path, "--video-size", "96", NULL};
    r = evaluate(dir, args);
    TU_CHECK(r.status == 0, "evaluate exited %d: %s", r.status, r.err);
    tu_result_free(&r);
    rg_model *m = NULL;
    rg_policy *p = NULL;
    char err[RG_ERRLEN];
    uint64_t seed;
    double altitude;
    assert_int_equal(rg_schedules_config(sched, &m, err, sizeof err), RG_OK);
    assert_int_equal(rg_policy_schedules(sched, m, &p, err, sizeof err), RG_OK);
    assert_int_equal(rg_policy_schedule_record(p, 0, &seed, &altitude), RG_OK);
    uint8_t *first = malloc(SIZE * SIZE * 3), *last = malloc(SIZE * SIZE * 3);
    check_gif(path, fly_policy(m, p, seed, first, last), first, last);
    free(first);
    free(last);
    rg_policy_free(p);
    rg_model_free(m);
    tu_remove_tree(dir);
}

static void evaluate_video_bad_size_or_unwritable_path_exits_2_without_output(void **state)
{
    (void)state;
    char dir[2048], path[2100], missing[2100];
    tu_tmpdir(dir, sizeof dir, "video-bad");
    snprintf(path, sizeof path, "%s/flight.gif", dir);
    snprintf(missing, sizeof missing, "%s/no/such/dir/flight.gif", dir);
    const char *sizes[3] = {"31", "4097", "12x"};
    for (int k = 0; k < 3; k++) {
        const char *args[] = {"--baseline", "idle", "--episodes", "1", "--video", path, "--video-size", sizes[k], NULL};
        tu_result r = evaluate(dir, args);
        TU_CHECK(r.status == 2 && strstr(r.err, "--video-size"), "--video-size %s: exit %d, '%s'", sizes[k], r.status,
                 r.err);
        tu_result_free(&r);
    }
    const char *args[] = {"--baseline", "idle", "--episodes", "1", "--video", missing, NULL};
    tu_result r = evaluate(dir, args);
    TU_CHECK(r.status == 2 && strstr(r.err, "evaluate: ") == r.err && r.out[0] == '\0',
             "unwritable --video: exit %d, out '%s', err '%s'", r.status, r.out, r.err);
    tu_result_free(&r);
    TU_CHECK(tu_dir_entries(dir) == 0, "evaluate left files in %s", dir);
    tu_remove_tree(dir);
}

static void bench_render_json_reports_frames_per_second_size_and_frames(void **state)
{
    (void)state;
    char dir[2048], capture[2100];
    tu_tmpdir(dir, sizeof dir, "bench-render");
    snprintf(capture, sizeof capture, "%s/run", dir);
    const char *args[] = {"--render", "48", "--frames", "7", "--config", "builtin:takeoff-hard", "--json", NULL};
    tu_result r = tu_run(RG_BIN_DIR "/bench", args, capture);
    double fps = 0;
    int size = 0, frames = 0;
    int got = sscanf(r.out, "{\"frames_per_second\": %lf, \"size\": %d, \"frames\": %d}", &fps, &size, &frames);
    TU_CHECK(r.status == 0 && got == 3 && fps > 0 && size == 48 && frames == 7, "bench --render: exit %d, '%s'",
             r.status, r.out);
    tu_result_free(&r);
    const char *bad[] = {"--render", "31", NULL};
    r = tu_run(RG_BIN_DIR "/bench", bad, capture);
    TU_CHECK(r.status == 2 && strstr(r.err, "--render"), "bench --render 31: exit %d, '%s'", r.status, r.err);
    tu_result_free(&r);
    tu_remove_tree(dir);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(evaluate_video_gif_decodes_with_steps_plus_one_frames_of_the_rendered_states),
    cmocka_unit_test(evaluate_video_of_schedules_is_the_first_recorded_flight_on_its_own_seed),
    cmocka_unit_test(evaluate_video_bad_size_or_unwritable_path_exits_2_without_output),
    cmocka_unit_test(bench_render_json_reports_frames_per_second_size_and_frames),
};

RG_TEST_MAIN(tests)

/* evaluate --video end to end: the GIF decodes (giflib's reader), holds one frame per step plus
 * the reset, has the asked size, and its frames are the rendered states; bad --video arguments
 * exit 2 without output. And bench --render's report. */
#include <gif_lib.h>
#include <stdlib.h>
#include <sys/mount.h>
#include <unistd.h>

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

/* A GIF that cannot be written names its path and the system's reason (giflib's own message only
 * guesses "disk full?"), exit 1, and leaves nothing: /dev/full through a link, and (as root) a
 * regular file on a full 64 KiB tmpfs. 400 x 400 frames pass the output's buffer mid-episode. */
static void evaluate_video_write_failure_names_the_path_and_the_system_reason(void **state)
{
    (void)state;
    char dir[2048], link[2100], mnt[2100], path[2200], want[2300];
    tu_tmpdir(dir, sizeof dir, "video-full");
    snprintf(link, sizeof link, "%s/full.gif", dir);
    snprintf(mnt, sizeof mnt, "%s/mnt", dir);
    assert_int_equal(symlink("/dev/full", link), 0);
    int tmpfs = tu_mount_tmpfs(mnt, "64k");
    snprintf(path, sizeof path, "%s/flight.gif", mnt);
    const char *targets[2] = {link, path};
    for (int k = 0; k < 1 + tmpfs; k++) {
        const char *args[] = {"--baseline", "pd", "--episodes", "1", "--video", targets[k], NULL};
        tu_result r = evaluate(dir, args);
        snprintf(want, sizeof want, "evaluate: %s: write failed: No space left on device\n", targets[k]);
        int ok = r.status == 1 && strcmp(r.err, want) == 0;
        char got[4096];
        snprintf(got, sizeof got, "exit %d, err '%s'", r.status, r.err);
        tu_result_free(&r);
        if (!ok) {
            if (tmpfs)
                umount(mnt);
            fail_msg("--video %s: %s, expected '%s'", targets[k], got, want);
        }
    }
    if (tmpfs) {
        int left = tu_dir_entries(mnt);
        umount(mnt);
        TU_CHECK(left == 0, "%d files left on the full file system", left);
    } else {
        print_message("no small tmpfs here (needs root): only /dev/full\n");
    }
    tu_remove_tree(dir);
}

/* A rocket that never lifts (builtin:paper without its main engine's force) flies to the end of
 * sim.duration: a video of an episode that could pass VIDEO_MAX_FRAMES frames, or
 * VIDEO_MAX_PIXELS pixels at its size, is refused before any work, exit 2, and nothing is written. */
static void evaluate_video_over_the_frame_or_pixel_limit_is_refused_before_any_work(void **state)
{
    (void)state;
    char dir[2048], config[2100], path[2100], text[1024];
    tu_tmpdir(dir, sizeof dir, "video-limit");
    snprintf(config, sizeof config, "%s/still.json", dir);
    snprintf(path, sizeof path, "%s/flight.gif", dir);
    // {duration s, size px, refused}: 10^7 steps; 2001 frames of 4096^2 (2^35 pixels); both under.
    const struct {
        const char *duration, *size;
        int refused;
        const char *why;
    } cases[] = {{"1000000", "32", 1, "10000001 frames of 32x32 pixels: over the limit of 100000 frames"},
                 {"200", "4096", 1, "2001 frames of 4096x4096 pixels: over the limit"},
                 {"20", "32", 0, ""}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        int n = snprintf(text, sizeof text,
                         "{\"rocket\": {\"mass\": 2513.74, \"height\": 10.0, \"inertia_transverse\": 171000.0,"
                         " \"inertia_axial\": 451000.61}, \"gravity\": 9.81, \"engines\": ["
                         "{\"name\": \"M1D\", \"force\": [0, 0, 0], \"position\": [-5, 0, 0], \"always_on\": true},"
                         "{\"name\": \"T1\", \"force\": [0, 1500, 0], \"position\": [5, 0, 0]}],"
                         " \"sim\": {\"dt\": 0.1, \"duration\": %s}, \"ground\": true}",
                         cases[k].duration);
        tu_write_file(config, text, (size_t)n);
        const char *args[] = {"--config", config, "--baseline",   "idle",        "--episodes", "1",
                              "--video",  path,   "--video-size", cases[k].size, NULL};
        tu_result r = evaluate(dir, args);
        if (cases[k].refused) {
            TU_CHECK(r.status == 2 && strstr(r.err, "evaluate: --video: ") == r.err && strstr(r.err, cases[k].why) &&
                         r.out[0] == '\0' && !tu_exists(path),
                     "duration %s at %s px: exit %d, out '%s', err '%s'", cases[k].duration, cases[k].size, r.status,
                     r.out, r.err);
        } else {
            TU_CHECK(r.status == 0 && tu_exists(path), "duration %s: exit %d, err '%s'", cases[k].duration, r.status,
                     r.err);
            unlink(path);
        }
        tu_result_free(&r);
    }
    unlink(config);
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
    cmocka_unit_test(evaluate_video_write_failure_names_the_path_and_the_system_reason),
    cmocka_unit_test(evaluate_video_over_the_frame_or_pixel_limit_is_refused_before_any_work),
    cmocka_unit_test(bench_render_json_reports_frames_per_second_size_and_frames),
};

RG_TEST_MAIN(tests)

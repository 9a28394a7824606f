/* Videos of episodes for the tools: an episode flown by a policy, rendered frame by frame
 * (rocketgym/render.h) into an animated GIF (gif.h) that plays in real time. */
#ifndef RG_APPS_VIDEO_H
#define RG_APPS_VIDEO_H

#include <stdint.h>

#include "rocketgym/agents.h"
#include "rocketgym/model.h"
#include "rocketgym/render.h"

/* Default frame side (pixels) of --video. */
#define VIDEO_DEFAULT_SIZE 400

/* The help of --video FILE, for the tools' --help. */
#define VIDEO_HELP                                                                                                \
    "write the first episode (with --schedule: the first recorded schedule on its own seed) as an animated GIF, " \
    "one frame at reset and one per step (steps + 1 frames, 1/dt frames per second; to convert: ffmpeg -i FILE "  \
    "-movflags faststart -pix_fmt yuv420p FILE.mp4)"

/* A video's limits: frames, and frames x width x height pixels (at 400 x 400, 107374 frames;
 * at 4096 x 4096, 1024). evaluate refuses before any work a --video whose config's longest
 * episode would pass them (video_fits). */
#define VIDEO_MAX_FRAMES 100000
#define VIDEO_MAX_PIXELS (1ull << 34)

/* Returns 0 when the longest episode of m (rg_model_max_steps + 1 frames) fits the limits at
 * size x size pixels, else prints why and returns RG_EXIT_USAGE. */
int video_fits(const char *tool, const rg_model *m, int size);

/* Flies the episode reset with seed key under p in m (rg_policy_act(p, obs, key, step)) and writes
 * it to path as a size x size GIF. On failure prints "tool: message" and returns RG_EXIT_FAIL (or
 * RG_EXIT_USAGE when path cannot be written), leaving no file behind; else RG_EXIT_OK, with the
 * number of frames in *frames (may be NULL). */
int video_episode(const char *tool, const rg_policy *p, const rg_model *m, uint64_t key, const char *path, int size,
                  int *frames);

/* Times rg_render_frame at size x size over frames renders of 256 states of an episode flown
 * under random actions (seed), the stepping untimed; writes frames per second. Returns RG_EXIT_*,
 * printing "tool: message" on failure. */
int video_bench(const char *tool, const rg_model *m, int size, long frames, uint64_t seed, double *fps);

/* Returns 0 when path can be written (probing it as the output would be), else prints why and
 * returns RG_EXIT_USAGE: tools call it before any work. */
int video_check(const char *tool, const char *path);

#endif

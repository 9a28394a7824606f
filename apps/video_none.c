/* Videos in a build without the renderer (-DRG_RENDER=OFF): --video is refused as a usage error. */
#include "video.h"

#include "cli.h"

int video_check(const char *tool, const char *path)
{
    cli_error(tool, "%s: this build has no renderer (configure with -DRG_RENDER=ON)", path);
    return RG_EXIT_USAGE;
}

int video_fits(const char *tool, const rg_model *m, int size)
{
    (void)tool, (void)m, (void)size; // video_check has refused --video already
    return RG_EXIT_OK;
}

int video_episode(const char *tool, const rg_policy *p, const rg_model *m, uint64_t key, const char *path, int size,
                  int *frames)
{
    (void)p, (void)m, (void)key, (void)size, (void)frames;
    return video_check(tool, path);
}

int video_bench(const char *tool, const rg_model *m, int size, long frames, uint64_t seed, double *fps)
{
    (void)m, (void)size, (void)frames, (void)seed, (void)fps;
    cli_error(tool, "--render: this build has no renderer (configure with -DRG_RENDER=ON)");
    return RG_EXIT_USAGE;
}

/* The task ladder: the benchmark's rungs, easiest first. The one list the tools (evaluate
 * --list-tasks, --tasks), the Python package (rocketgym.tasks(), its Gymnasium ids) and
 * bench/leaderboard.sh read. A rung joins with its two configs (configs/NAME.json and its
 * continuous form NAME-continuous.json, both embedded in CMakeLists.txt) and a row here. */
#include <stddef.h>

#include "rocketgym/model.h"

/* A rung named name ("takeoff"), its Gymnasium id stem-vversion ("RocketTakeoff", 0:
 * RocketTakeoff-v0), its continuous form builtin:name-continuous, id stemContinuous-vversion. */
#define RUNG(name, stem, version, summary)                                                 \
    {                                                                                      \
        name, "builtin:" name, stem "-v" #version, summary, "builtin:" name "-continuous", \
            stem "Continuous-v" #version                                                   \
    }

static const rg_rung ladder[] = {
    RUNG("takeoff", "RocketTakeoff", 0,
         "Earth, Mars or Moon gravity, a randomized rocket; keep within 0.3 rad of vertical"),
    RUNG("takeoff-hard", "RocketTakeoffHard", 0,
         "as takeoff, with a random roll, wider attitude perturbations and 3 s of gas per thruster"),
    RUNG("takeoff-air", "RocketTakeoffAir", 0,
         "as takeoff in air: a light wind against a finless body, the main engine throttleable to 0.57"),
    RUNG("takeoff-gusts", "RocketTakeoffGusts", 0,
         "as takeoff-air in a moderate wind, with Dryden turbulence and a 1-cosine gust"),
    RUNG("takeoff-hardware", "RocketTakeoffHardware", 0,
         "as takeoff-gusts on real hardware: propellant, misalignment, a noisy, biased, late gyro"),
};

const rg_rung *rg_ladder_rung(int index)
{
    return index >= 0 && (size_t)index < sizeof ladder / sizeof ladder[0] ? &ladder[index] : NULL;
}

/* rocketgym: the paper's 6-DOF rocket take-off model as a reinforcement-learning environment.
 * Data flows config -> model -> physics/simulation -> environment -> agents. */
#ifndef ROCKETGYM_H
#define ROCKETGYM_H

#include "rocketgym/agents.h"
#include "rocketgym/analysis.h"
#include "rocketgym/env.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "rocketgym/physics.h"
#include "rocketgym/rng.h"
#include "rocketgym/schedule.h"
#include "rocketgym/sim.h"
#include "rocketgym/vec.h"
#include "rocketgym/version.h"

#endif

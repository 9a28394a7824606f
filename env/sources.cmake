list(APPEND RG_SOURCES
  env/version.c
  env/rng.c
  env/jsonutil.c
  env/param.c
  env/model.c
  env/dynamics.c
  env/schedule.c
  env/sim.c
  env/io.c
)
list(APPEND RG_SOURCES
  env/spaces.c
  env/batch.c
  env/pool.c
  env/env.c
  env/vec.c
)

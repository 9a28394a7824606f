# Internal utilities (JSON helpers, durable files, the thread pool, distributions, schedule JSON):
# no exported symbol; compiled into each shared library that uses them (hidden there) and into
# the static environment library.
list(APPEND RG_UTIL_SOURCES
  env/jsonutil.c
  env/io.c
  env/pool.c
  env/param.c
  env/schedule_json.c
)
# The environment library (librocketgym): config -> model -> physics/simulation -> env, vec.
list(APPEND RG_ENV_SOURCES
  env/version.c
  env/rng.c
  env/model.c
  env/dynamics.c
  env/schedule.c
  env/sim.c
)
list(APPEND RG_ENV_SOURCES
  env/spaces.c
  env/batch.c
  env/sim_batch.c
  env/env.c
  env/vec.c
)

# Internal utilities (JSON helpers, durable files, the thread pool, distributions, schedule JSON):
# no exported symbol; compiled into each shared library that uses them (hidden there) and into
# the static environment library. They see only the public headers and each other.
list(APPEND RG_UTIL_SOURCES
  util/jsonutil.c
  util/io.c
  util/pool.c
  util/param.c
  util/schedule_json.c
)

# Internal utilities (JSON helpers, durable files and buffered output, the thread pool and a
# fork-join loop on it, distributions, schedule JSON, the engines of the paper's situations):
# no exported symbol; compiled into each shared library that uses them (hidden there) and into
# the static environment library. They see only the public headers and each other.
list(APPEND RG_UTIL_SOURCES
  util/jsonutil.c
  util/io.c
  util/pool.c
  util/param.c
  util/schedule_json.c
  util/parallel.c
  util/bufout.c
  util/situation.c
)

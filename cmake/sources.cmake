# The libraries' sources, in data-flow order: config -> model -> env -> analysis -> agents.
# Each directory lists its own files in sources.cmake; RG_SOURCES is all of them (the fuzz build).
set(RG_UTIL_SOURCES "")
set(RG_ENV_SOURCES "")
set(RG_ANALYSIS_SOURCES "")
set(RG_AGENTS_SOURCES "")
include(${PROJECT_SOURCE_DIR}/util/sources.cmake)
include(${PROJECT_SOURCE_DIR}/env/sources.cmake)
include(${PROJECT_SOURCE_DIR}/analysis/sources.cmake)
include(${PROJECT_SOURCE_DIR}/agents/sources.cmake)
set(RG_SOURCES ${RG_UTIL_SOURCES} ${RG_ENV_SOURCES} ${RG_ANALYSIS_SOURCES} ${RG_AGENTS_SOURCES})

# The library's sources, in data-flow order: config -> model -> env -> analysis -> agents.
# Each directory lists its own files in sources.cmake.
set(RG_SOURCES "")
foreach(dir env analysis agents)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/sources.cmake)
    include(${CMAKE_SOURCE_DIR}/${dir}/sources.cmake)
  endif()
endforeach()

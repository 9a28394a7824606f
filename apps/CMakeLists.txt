# One small main per tool, each over the static library and the shared CLI helpers.
add_library(rg_cli STATIC cli.c)
target_link_libraries(rg_cli PUBLIC rocketgym_static)

set(RG_TOOLS simulate linearize sensitivity bench train evaluate)
foreach(tool IN LISTS RG_TOOLS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}.c)
    add_executable(${tool} ${tool}.c)
    target_link_libraries(${tool} PRIVATE rg_cli)
  endif()
endforeach()

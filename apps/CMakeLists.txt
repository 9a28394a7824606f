# One small main per tool, each over the static libraries and the shared CLI helpers. The tools
# may use the libraries' internals (env/io.h, analysis/sens_rows.h): they see the private headers.
add_library(rg_cli STATIC cli.c cli_mpi.c)
rg_target_defaults(rg_cli)
target_include_directories(rg_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/env
                                         ${PROJECT_SOURCE_DIR}/analysis)
target_link_libraries(rg_cli PUBLIC rocketgym_agents_static rocketgym_analysis_static)
if(RG_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(rg_cli PUBLIC MPI::MPI_C)
  target_compile_definitions(rg_cli PRIVATE RG_HAVE_MPI)
endif()

set(RG_TOOLS simulate linearize sensitivity bench train evaluate)
foreach(tool IN LISTS RG_TOOLS)
  add_executable(${tool} ${tool}.c)
  rg_target_defaults(${tool})
  target_link_libraries(${tool} PRIVATE rg_cli)
endforeach()
set(RG_TOOLS ${RG_TOOLS} PARENT_SCOPE)

# Videos for evaluate --video (GIF, giflib) and bench --render, with the renderer; without it
# video_none.c refuses --video.
if(TARGET rocketgym_render_static)
  find_package(GIF REQUIRED)
  add_library(rg_video STATIC video.c gif.c)
  rg_target_defaults(rg_video)
  target_link_libraries(rg_video PUBLIC rg_cli rocketgym_render_static GIF::GIF)
  target_compile_definitions(rg_video PUBLIC RG_HAVE_RENDER)
else()
  add_library(rg_video STATIC video_none.c)
  rg_target_defaults(rg_video)
  target_link_libraries(rg_video PUBLIC rg_cli)
endif()
foreach(tool evaluate bench)
  if(TARGET ${tool})
    target_link_libraries(${tool} PRIVATE rg_video)
  endif()
endforeach()

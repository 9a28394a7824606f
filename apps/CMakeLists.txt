# One small main per tool, each over the static libraries and the shared CLI helpers. The tools
# see the public headers, the internal utilities (util/io.h: durable output) and apps/ itself.
add_library(rg_cli STATIC cli.c cli_agree.c cli_mpi.c cli_opts.c cli_signal.c)
rg_target_defaults(rg_cli)
rg_sees(rg_cli PUBLIC ${RG_SEES_apps})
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

# The tools' own formats, outside the libraries' API: engine lists and names (simulate,
# linearize, evaluate), the sensitivity tool's --rows files.
add_library(rg_formats STATIC masks.c sens_rows.c)
rg_target_defaults(rg_formats)
rg_sees(rg_formats PUBLIC ${RG_SEES_apps})
target_link_libraries(rg_formats PUBLIC rocketgym_analysis_static)
foreach(tool simulate linearize sensitivity evaluate)
  target_link_libraries(${tool} PRIVATE rg_formats)
endforeach()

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

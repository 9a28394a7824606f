# The include rule: which directories' headers the files of each directory may include, besides
# the public headers (include/rocketgym/). Each directory sees its own internals and the shared
# internal utilities (util/), nothing of another directory's; the tests are white-box and may open
# a library directory's internals (each test target names the ones it opens). The compile lines
# follow this table (rg_sees); tests/layering.cmake checks every #include of the tree against it
# (tests/layering/check.sh).
set(RG_LAYERS include util env agents analysis render apps python examples tests)
set(RG_SEES_include "")
set(RG_SEES_util util)
set(RG_SEES_env util env)
set(RG_SEES_agents util agents)
set(RG_SEES_analysis util analysis)
set(RG_SEES_render render)
set(RG_SEES_apps util apps)
set(RG_SEES_python "")
set(RG_SEES_examples "")
set(RG_SEES_tests util tests env agents analysis apps)

# rg_sees(TARGET SCOPE DIR...): TARGET's include path is the public headers and DIR... (each one
# a directory of the tree, e.g. util env), with SCOPE PRIVATE or PUBLIC.
function(rg_sees tgt scope)
  set(dirs ${PROJECT_SOURCE_DIR}/include)
  foreach(d IN LISTS ARGN)
    list(APPEND dirs ${PROJECT_SOURCE_DIR}/${d})
  endforeach()
  target_include_directories(${tgt} ${scope} ${dirs})
endfunction()

# The Python package's extension module rocketgym._core (python/src/: core.c, the module and its
# shared conversions, and a file per type), linked against the shared libraries through their
# public API. Built when RG_PYTHON is ON (pip install sets it through
# pyproject.toml); `pip install .` then installs the module, librocketgym.so.1 and
# librocketgym_agents.so.1 (and librocketgym_render.so.1) into the package directory (install
# component "python"), found through RPATH $ORIGIN, and the tools, when they are built, into
# rocketgym/bin (the `rocketgym TOOL` command runs them: python/rocketgym/_tools.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)

Python3_add_library(rg_python_core MODULE WITH_SOABI src/core.c src/py_model.c src/py_env.c src/py_vec.c
                    src/py_policy.c)
rg_target_defaults(rg_python_core)
set_target_properties(rg_python_core PROPERTIES OUTPUT_NAME _core INSTALL_RPATH "$ORIGIN"
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/rocketgym)
target_link_libraries(rg_python_core PRIVATE rocketgym rocketgym_agents Python3::NumPy)
target_compile_definitions(rg_python_core PRIVATE NPY_TARGET_VERSION=NPY_1_23_API_VERSION)
# numpy's headers first: Debian's python3-numpy also puts (its own, older) numpy headers under
# the interpreter's include directory.
target_include_directories(rg_python_core BEFORE PRIVATE ${Python3_NumPy_INCLUDE_DIRS})

set(_rg_python_libs rocketgym rocketgym_agents)
# The renderer (render_mode="rgb_array") when it is built (RG_RENDER, cairo).
if(TARGET rocketgym_render)
  target_link_libraries(rg_python_core PRIVATE rocketgym_render)
  target_compile_definitions(rg_python_core PRIVATE RG_HAVE_RENDER)
  list(APPEND _rg_python_libs rocketgym_render)
endif()

install(TARGETS rg_python_core LIBRARY DESTINATION rocketgym COMPONENT python)
# Each library once, under its SONAME (what the extension and the loader ask for): a wheel holds
# no symbolic links, so installing the versioned file and its SONAME link would ship two copies.
# Copied as built, so built with their install RPATH ($ORIGIN: they sit side by side in both
# places).
set_target_properties(${_rg_python_libs} PROPERTIES BUILD_WITH_INSTALL_RPATH ON)
foreach(lib IN LISTS _rg_python_libs)
  get_target_property(_sover ${lib} SOVERSION)
  install(PROGRAMS $<TARGET_FILE:${lib}> DESTINATION rocketgym COMPONENT python
          RENAME ${CMAKE_SHARED_LIBRARY_PREFIX}${lib}${CMAKE_SHARED_LIBRARY_SUFFIX}.${_sover})
endforeach()

# The tools (the same executables as a CMake build's bin/), when they are built (pyproject.toml
# turns RG_BUILD_TOOLS on for a wheel): static over the libraries, so they need no RPATH of ours.
if(RG_BUILD_TOOLS)
  install(TARGETS ${RG_TOOLS} RUNTIME DESTINATION rocketgym/bin COMPONENT python)
endif()

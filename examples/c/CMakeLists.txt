# The C examples built against an installed rocketgym, as a project of your own would:
#   cmake -S examples/c -B build-examples -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build-examples && build-examples/random_agent && build-examples/pd_agent
cmake_minimum_required(VERSION 3.18)
project(rocketgym_examples LANGUAGES C CXX)

find_package(rocketgym 1.0 CONFIG REQUIRED COMPONENTS agents analysis)
message(STATUS "Found rocketgym ${rocketgym_VERSION}")

# The environment alone (C).
add_executable(random_agent random_agent.c)
target_link_libraries(random_agent PRIVATE rocketgym::rocketgym)

# The agents and analysis libraries (C++).
add_executable(pd_agent pd_agent.cpp)
target_link_libraries(pd_agent PRIVATE rocketgym::agents rocketgym::analysis)

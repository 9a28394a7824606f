cmake_minimum_required(VERSION 3.18)

# The version lives in include/rocketgym/version.h; read it from there.
file(STRINGS include/rocketgym/version.h _rg_ver REGEX "#define RG_VERSION_(MAJOR|MINOR|PATCH) ")
string(REGEX MATCH "MAJOR ([0-9]+)" _m "${_rg_ver}")
set(RG_MAJOR ${CMAKE_MATCH_1})
string(REGEX MATCH "MINOR ([0-9]+)" _m "${_rg_ver}")
set(RG_MINOR ${CMAKE_MATCH_1})
string(REGEX MATCH "PATCH ([0-9]+)" _m "${_rg_ver}")
set(RG_PATCH ${CMAKE_MATCH_1})

project(rocketgym VERSION ${RG_MAJOR}.${RG_MINOR}.${RG_PATCH} LANGUAGES C)

option(RG_WERROR "Treat warnings as errors (CI)" OFF)
option(RG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RG_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RG_PYTHON_TESTS "Register the Python tests with CTest" ON)
option(RG_MPI "Build the tools' --mpi mode against Open MPI" OFF)
option(RG_RENDER "Build the renderer (librocketgym_render, cairo) and the tools' --video" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_C_FLAGS_RELEASE "-O3")

# IEEE-exact and reproducible: never -ffast-math, and no FMA contraction.
add_compile_options(-Wall -Wextra -Wshadow -Wconversion -Wstrict-prototypes -Wmissing-prototypes
                    -ffp-contract=off -fno-math-errno)
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(RG_WERROR)
  add_compile_options(-Werror)
endif()
if(RG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)

# Embedded configs: the tools work from any directory.
set(RG_BUILTINS paper=${CMAKE_SOURCE_DIR}/configs/paper.json
                takeoff=${CMAKE_SOURCE_DIR}/configs/takeoff.json
                takeoff-hard=${CMAKE_SOURCE_DIR}/configs/takeoff-hard.json)
if(EXISTS ${CMAKE_SOURCE_DIR}/configs/sensitivity.json)
  list(APPEND RG_BUILTINS sensitivity=${CMAKE_SOURCE_DIR}/configs/sensitivity.json)
endif()
set(_rg_cfg_files "")
foreach(pair IN LISTS RG_BUILTINS)
  string(REPLACE "=" ";" parts "${pair}")
  list(GET parts 1 path)
  list(APPEND _rg_cfg_files ${path})
endforeach()
string(REPLACE ";" "|" _rg_builtins_arg "${RG_BUILTINS}")
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/builtin_configs.c
  COMMAND ${CMAKE_COMMAND} "-DCONFIGS=${_rg_builtins_arg}" -DOUT=${CMAKE_BINARY_DIR}/builtin_configs.c
          -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${_rg_cfg_files} ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding configs"
  VERBATIM)

include(cmake/sources.cmake)

add_library(rg_objects OBJECT ${RG_SOURCES} ${CMAKE_BINARY_DIR}/builtin_configs.c)
target_include_directories(rg_objects PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${CMAKE_SOURCE_DIR}/env ${CMAKE_SOURCE_DIR}/analysis ${CMAKE_SOURCE_DIR}/agents)
target_compile_definitions(rg_objects PRIVATE RG_BUILDING)
target_link_libraries(rg_objects PUBLIC PkgConfig::CJSON ZLIB::ZLIB Threads::Threads PkgConfig::LAPACKE m)

add_library(rocketgym SHARED $<TARGET_OBJECTS:rg_objects>)
target_link_libraries(rocketgym PRIVATE PkgConfig::CJSON ZLIB::ZLIB Threads::Threads PkgConfig::LAPACKE m)
target_include_directories(rocketgym PUBLIC ${CMAKE_SOURCE_DIR}/include)
set_target_properties(rocketgym PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${RG_MAJOR})

add_library(rocketgym_static STATIC $<TARGET_OBJECTS:rg_objects>)
target_link_libraries(rocketgym_static PUBLIC PkgConfig::CJSON ZLIB::ZLIB Threads::Threads PkgConfig::LAPACKE m)
target_include_directories(rocketgym_static PUBLIC ${CMAKE_SOURCE_DIR}/include)
set_target_properties(rocketgym_static PROPERTIES OUTPUT_NAME rocketgym)
target_compile_definitions(rocketgym_static INTERFACE RG_STATIC)

if(RG_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(apps)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
  if(RG_PYTHON_TESTS)
    add_subdirectory(python)
  endif()
endif()
if(RG_FUZZ AND EXISTS ${CMAKE_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()

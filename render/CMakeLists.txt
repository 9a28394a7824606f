# The renderer: its own library over cairo, so librocketgym keeps its dependency set.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
set(RG_RENDER_SOURCES render.c font.c)

add_library(rg_render_objects OBJECT ${RG_RENDER_SOURCES})
target_include_directories(rg_render_objects PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(rg_render_objects PRIVATE RG_BUILDING)
target_link_libraries(rg_render_objects PUBLIC PkgConfig::CAIRO)

add_library(rocketgym_render SHARED $<TARGET_OBJECTS:rg_render_objects>)
target_link_libraries(rocketgym_render PUBLIC rocketgym PRIVATE PkgConfig::CAIRO m)
target_include_directories(rocketgym_render PUBLIC ${CMAKE_SOURCE_DIR}/include)
# $ORIGIN: it finds librocketgym.so.0 beside it, in the build tree and wherever both are copied
# together (a Python package).
set_target_properties(rocketgym_render PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${RG_MAJOR}
                      BUILD_RPATH "$ORIGIN" INSTALL_RPATH "$ORIGIN")

add_library(rocketgym_render_static STATIC $<TARGET_OBJECTS:rg_render_objects>)
target_link_libraries(rocketgym_render_static PUBLIC rocketgym_static PkgConfig::CAIRO m)
target_include_directories(rocketgym_render_static PUBLIC ${CMAKE_SOURCE_DIR}/include)
set_target_properties(rocketgym_render_static PROPERTIES OUTPUT_NAME rocketgym_render)

# cmake --install: headers, the shared and static libraries, the tools, the builtin configs, a
# pkg-config file per library and the CMake package (find_package(rocketgym CONFIG) gives
# rocketgym::rocketgym, rocketgym::agents, rocketgym::analysis and their *_static). Every
# installed path is relative to the prefix, so the prefix may be moved.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(RG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rocketgym)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/rocketgym DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(TARGETS ${RG_LIBRARIES} EXPORT rocketgymTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} NAMELINK_COMPONENT Development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(_rg_static "")
foreach(lib IN LISTS RG_LIBRARIES)
  list(APPEND _rg_static ${lib}_static)
endforeach()
install(TARGETS ${_rg_static} EXPORT rocketgymStaticTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ${RG_TOOLS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${_rg_cfg_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/rocketgym/configs)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rocketgym)

install(EXPORT rocketgymTargets NAMESPACE rocketgym:: DESTINATION ${RG_CMAKE_DIR})
install(EXPORT rocketgymStaticTargets NAMESPACE rocketgym:: DESTINATION ${RG_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rocketgymConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/rocketgymConfig.cmake INSTALL_DESTINATION ${RG_CMAKE_DIR})
# The ABI policy (docs/c-library.md): a new MAJOR breaks it, so only the same MAJOR is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rocketgymConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rocketgymConfig.cmake ${PROJECT_BINARY_DIR}/rocketgymConfigVersion.cmake
        DESTINATION ${RG_CMAKE_DIR})

# pkg-config: prefix is found from the .pc file's own place (${pcfiledir}).
file(RELATIVE_PATH RG_PC_PREFIX /root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /root)
string(REGEX REPLACE "/$" "" RG_PC_PREFIX "${RG_PC_PREFIX}")
set(RG_PC_rocketgym_DESC "rocketgym environment: 6-DOF rocket take-off model, single and vector envs")
set(RG_PC_rocketgym_REQUIRES "")
set(RG_PC_rocketgym_PRIVATE "libcjson zlib")
set(RG_PC_rocketgym_agents_DESC "rocketgym agents: policies, evaluation and training")
set(RG_PC_rocketgym_agents_REQUIRES "rocketgym = ${PROJECT_VERSION}")
set(RG_PC_rocketgym_agents_PRIVATE "libcjson zlib")
set(RG_PC_rocketgym_analysis_DESC "rocketgym analysis: linearization and Sobol sensitivity")
set(RG_PC_rocketgym_analysis_REQUIRES "rocketgym = ${PROJECT_VERSION}")
set(RG_PC_rocketgym_analysis_PRIVATE "libcjson zlib lapacke")
set(RG_PC_rocketgym_render_DESC "rocketgym renderer: RGB frames of an environment's state")
set(RG_PC_rocketgym_render_REQUIRES "rocketgym = ${PROJECT_VERSION}")
set(RG_PC_rocketgym_render_PRIVATE "cairo")
foreach(lib IN LISTS RG_LIBRARIES)
  string(REPLACE "_" "-" RG_PC_NAME ${lib})
  set(RG_PC_LIB ${lib})
  set(RG_PC_DESC ${RG_PC_${lib}_DESC})
  set(RG_PC_REQUIRES ${RG_PC_${lib}_REQUIRES})
  set(RG_PC_PRIVATE ${RG_PC_${lib}_PRIVATE})
  configure_file(${PROJECT_SOURCE_DIR}/cmake/rocketgym.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/${RG_PC_NAME}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/${RG_PC_NAME}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()

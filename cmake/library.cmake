# The installed library: libburrow.so (core, media, engine, robot, cosim, plan and
# the scenario module), its public headers under include/burrow/, the
# burrow executable, a CMake package (find_package(burrow) -> burrow::burrow)
# and a pkg-config file (burrow.pc). The module libraries are compiled with
# hidden visibility: libburrow.so exports the BW_API functions only
# (scripts/bw-api checks both ways). The project's VERSION is the one version:
# version.h, bw_version(), `burrow --version`, the SONAME, the package files
# and the Python package all read it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# the headers a library user includes (<burrow/NAME.h>); they include each
# other with quotes, which resolves inside include/burrow/ once installed
set(BW_PUBLIC_HEADERS
  ${PROJECT_SOURCE_DIR}/include/burrow.h
  ${PROJECT_SOURCE_DIR}/core/include/core.h
  ${PROJECT_BINARY_DIR}/core/include/version.h
  ${PROJECT_SOURCE_DIR}/media/include/media.h
  ${PROJECT_SOURCE_DIR}/engine/include/engine.h
  ${PROJECT_SOURCE_DIR}/robot/include/robot.h
  ${PROJECT_SOURCE_DIR}/robot/include/actuator.h
  ${PROJECT_SOURCE_DIR}/robot/include/assembly.h
  ${PROJECT_SOURCE_DIR}/robot/include/geometry.h
  ${PROJECT_SOURCE_DIR}/robot/include/kinematics.h
  ${PROJECT_SOURCE_DIR}/robot/include/thrust.h
  ${PROJECT_SOURCE_DIR}/cosim/include/cosim.h
  ${PROJECT_SOURCE_DIR}/cosim/include/steer.h
  ${PROJECT_SOURCE_DIR}/cosim/include/traj.h
  ${PROJECT_SOURCE_DIR}/plan/include/plan.h
  ${PROJECT_SOURCE_DIR}/app/scenario/include/case.h)
# the module libraries libburrow.so is made of
set(BW_LIBRARY_TARGETS burrow_core burrow_media burrow_engine burrow_robot burrow_cosim
    burrow_plan burrow_app_scenario)

# hidden visibility for the libraries libburrow.so is made of (the
# application's targets keep the default: with it hidden in the plotting
# code, LeakSanitizer reports fontconfig's caches behind PLplot as leaks)
set_target_properties(${BW_LIBRARY_TARGETS} burrow_media_octomap PROPERTIES
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

if(BURROW_SHARED)
  set(objects $<TARGET_OBJECTS:burrow_media_octomap>)
  foreach(t IN LISTS BW_LIBRARY_TARGETS)
    list(APPEND objects $<TARGET_OBJECTS:${t}>)
  endforeach()
  add_library(burrow_shared SHARED ${objects})
  # the modules' own link dependencies (ODE, libccd, OctoMap, Assimp, GSL,
  # SUNDIALS, inih): every symbol is defined by the objects above, so the
  # archives contribute nothing else
  target_link_libraries(burrow_shared PRIVATE ${BW_LIBRARY_TARGETS})
  target_include_directories(burrow_shared INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  foreach(t IN LISTS BW_LIBRARY_TARGETS)
    target_include_directories(burrow_shared INTERFACE
      $<BUILD_INTERFACE:$<TARGET_PROPERTY:${t},INTERFACE_INCLUDE_DIRECTORIES>>)
  endforeach()
  # 0.x: a minor release may change the ABI, so the SONAME carries it
  # (libburrow.so.0.1); from 1.0 on the major version alone
  if(PROJECT_VERSION_MAJOR EQUAL 0)
    set(bw_soversion ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  else()
    set(bw_soversion ${PROJECT_VERSION_MAJOR})
  endif()
  set_target_properties(burrow_shared PROPERTIES
    OUTPUT_NAME burrow
    EXPORT_NAME burrow
    VERSION ${PROJECT_VERSION}
    SOVERSION ${bw_soversion}
    LINKER_LANGUAGE CXX
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
  # every symbol resolved at link time: a module missing from the list fails here
  target_link_options(burrow_shared PRIVATE -Wl,--no-undefined
                      -Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/burrow.map)
  set_property(TARGET burrow_shared APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/burrow.map)
  add_library(burrow::burrow ALIAS burrow_shared)

  install(TARGETS burrow_shared EXPORT burrowTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT burrowTargets NAMESPACE burrow:: FILE burrowTargets.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burrow)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/burrowConfig.cmake.in
    ${PROJECT_BINARY_DIR}/burrowConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burrow)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/burrowConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/burrowConfig.cmake ${PROJECT_BINARY_DIR}/burrowConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burrow)
  file(RELATIVE_PATH BW_PC_PREFIX_REL /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  string(REGEX REPLACE "/$" "" BW_PC_PREFIX_REL "${BW_PC_PREFIX_REL}")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/burrow.pc.in ${PROJECT_BINARY_DIR}/burrow.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/burrow.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
install(FILES ${BW_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/burrow)
install(TARGETS burrow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `cmake --install`: the headers (include/fcvio/<module>/*.hpp), the static
# libraries, the fcvio app (if built) and the CMake package
# (lib/cmake/fcvio/fcvioConfig.cmake) exporting fcvio::<module> for every module
# that was built, and fcvio::fcvio, all of them. Included from the top-level
# CMakeLists.txt once the modules and the app are defined.
include(CMakePackageConfigHelpers)

get_property(FCVIO_EXPORTED_MODULES GLOBAL PROPERTY FCVIO_EXPORTED_MODULES)

# The umbrella target; named fcvio_fcvio because `fcvio` is the app.
add_library(fcvio_fcvio INTERFACE)
set_target_properties(fcvio_fcvio PROPERTIES EXPORT_NAME fcvio)
add_library(fcvio::fcvio ALIAS fcvio_fcvio)
set(fcvio_targets fcvio_fcvio)
foreach(module ${FCVIO_EXPORTED_MODULES})
  target_link_libraries(fcvio_fcvio INTERFACE fcvio::${module})
  list(APPEND fcvio_targets fcvio_${module})
  # frontend_params is one header of frontend/, installed on its own so that
  # config's headers find it in a build without OpenCV.
  if(module STREQUAL "frontend_params")
    install(FILES ${PROJECT_SOURCE_DIR}/src/fcvio/frontend/frontend_params.hpp
      DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fcvio/frontend)
  else()
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/fcvio/${module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fcvio/${module}
      FILES_MATCHING PATTERN "*.hpp")
  endif()
endforeach()
if(TARGET fcvio_runner)
  install(FILES ${PROJECT_BINARY_DIR}/generated/fcvio/runner/version.hpp
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fcvio/runner)
endif()

install(TARGETS ${fcvio_targets} EXPORT fcvioTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET fcvio)
  install(TARGETS fcvio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

set(FCVIO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fcvio)
install(EXPORT fcvioTargets NAMESPACE fcvio:: DESTINATION ${FCVIO_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fcvioConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fcvioConfig.cmake INSTALL_DESTINATION ${FCVIO_INSTALL_CMAKEDIR})
# 0.x: a minor release may break the API, so only the same minor version matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fcvioConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fcvioConfig.cmake ${PROJECT_BINARY_DIR}/fcvioConfigVersion.cmake
  DESTINATION ${FCVIO_INSTALL_CMAKEDIR})

string(REPLACE ";" " " fcvio_summary "${FCVIO_EXPORTED_MODULES}")
message(STATUS "fcvio ${PROJECT_VERSION}: modules ${fcvio_summary}; app ${FCVIO_BUILD_APPS}, tests ${FCVIO_BUILD_TESTS}, "
  "bench ${FCVIO_BUILD_BENCH}")

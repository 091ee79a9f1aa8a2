# One GoogleTest executable per reader: test_<name>.cpp files, each linked on its own.
file(GLOB FCVIO_DATASET_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${FCVIO_DATASET_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fcvio::datasets GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    FCVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  fcvio_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES TIMEOUT ${FCVIO_TIMEOUT_300})
endforeach()

# One GoogleTest executable per reader: test_<name>.cpp files, each linked on its own.
file(GLOB FCVIO_DATASET_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${FCVIO_DATASET_TESTS})
  get_filename_component(name ${src} NAME_WE)
  fcvio_test(${name} SOURCES ${src} LIBS fcvio::datasets fcvio::io opencv_imgcodecs
    SHARED_DATA SOURCE_DIR TIMEOUT ${FCVIO_TIMEOUT_300})
endforeach()

include(GoogleTest)
# One folder per module; each registers its GoogleTest executable(s).
foreach(dir geometry imu filter sim io eval runner e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# libFuzzer targets, one per parser (built only with -DFCVIO_FUZZ=ON and clang;
# see `make fuzz`). The library code they link is instrumented by the
# top-level FCVIO_FUZZ flags; here only the fuzzer's main is added.
set(FCVIO_FUZZ_TARGETS fuzz_oxts fuzz_kitti_timestamps fuzz_kitti_calib fuzz_euroc_csv
  fuzz_euroc_yaml fuzz_config fuzz_kitti_poses fuzz_tum_poses)
foreach(name ${FCVIO_FUZZ_TARGETS})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fcvio::config fcvio::datasets fcvio::io)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  fcvio_warnings(${name})
endforeach()
add_custom_target(fuzz_all DEPENDS ${FCVIO_FUZZ_TARGETS})

# libFuzzer targets, one per parser (built only with -DFCVIO_FUZZ=ON and clang;
# see `make fuzz`), each linked with the module of its parser. The library code
# they link is instrumented by the top-level FCVIO_FUZZ flags; here only the
# fuzzer's main is added.
set(FCVIO_FUZZ_TARGETS_datasets fuzz_oxts fuzz_kitti_timestamps fuzz_kitti_calib fuzz_euroc_csv fuzz_euroc_yaml)
set(FCVIO_FUZZ_TARGETS_io fuzz_kitti_poses fuzz_tum_poses)
set(FCVIO_FUZZ_TARGETS_config fuzz_config)
set(FCVIO_FUZZ_TARGETS)
foreach(module datasets io config)
  foreach(name ${FCVIO_FUZZ_TARGETS_${module}})
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE fcvio::${module})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    fcvio_warnings(${name})
    list(APPEND FCVIO_FUZZ_TARGETS ${name})
  endforeach()
endforeach()
add_custom_target(fuzz_all DEPENDS ${FCVIO_FUZZ_TARGETS})

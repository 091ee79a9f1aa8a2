# The command-line app: build/apps/fcvio (in whatever build tree is used).
add_executable(fcvio main.cpp progress.cpp eval_command.cpp run_dataset.cpp bench.cpp bench_tasks.cpp bench_resume.cpp
  bench_shard.cpp bench_sim.cpp report_command.cpp)
target_link_libraries(fcvio PRIVATE fcvio::runner fcvio::config fcvio::datasets fcvio::sim fcvio::io
  fcvio::eval nlohmann_json::nlohmann_json CLI11::CLI11)
# Without the report module (FCVIO_BUILD_REPORT=OFF) `fcvio report` says so
# and exits 1, and runs end without figures (report_command.cpp).
if(TARGET fcvio::report)
  target_link_libraries(fcvio PRIVATE fcvio::report)
  target_compile_definitions(fcvio PRIVATE FCVIO_WITH_REPORT=1)
else()
  target_compile_definitions(fcvio PRIVATE FCVIO_WITH_REPORT=0)
endif()
fcvio_warnings(fcvio)

# The command-line app: build/apps/fcvio (in whatever build tree is used).
add_executable(fcvio main.cpp progress.cpp eval_command.cpp run_dataset.cpp bench.cpp bench_tasks.cpp bench_resume.cpp
  bench_shard.cpp bench_sim.cpp report_command.cpp)
target_link_libraries(fcvio PRIVATE fcvio::runner fcvio::report fcvio::config fcvio::datasets fcvio::sim fcvio::io
  fcvio::eval nlohmann_json::nlohmann_json CLI11::CLI11)
fcvio_warnings(fcvio)

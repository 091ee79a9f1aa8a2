# Benchmarks (Google Benchmark): speed, not correctness. `make bench` runs them.
add_executable(bench_update bench_update.cpp)
target_include_directories(bench_update PRIVATE ${PROJECT_SOURCE_DIR}/tests/filter)
target_link_libraries(bench_update PRIVATE fcvio::filter fcvio::runner benchmark::benchmark)
fcvio_warnings(bench_update)

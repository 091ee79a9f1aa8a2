# The command-line app: build/apps/fcvio (in whatever build tree is used).
add_executable(fcvio main.cpp progress.cpp)
target_link_libraries(fcvio PRIVATE fcvio::runner fcvio::io CLI11::CLI11)
fcvio_warnings(fcvio)

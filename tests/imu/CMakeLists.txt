fcvio_test(test_imu SOURCES test_propagation.cpp LIBS fcvio::imu fcvio::geometry)

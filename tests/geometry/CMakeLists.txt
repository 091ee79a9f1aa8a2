fcvio_test(test_geometry SOURCES test_so3.cpp test_trifocal.cpp LIBS fcvio::geometry fcvio::core)

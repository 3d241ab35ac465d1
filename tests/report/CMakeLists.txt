exitance_test(report_test SOURCES grid_image_test.cpp LIBS exitance::report)

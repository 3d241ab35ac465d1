exitance_test(gpu_test SOURCES kernel_test.cpp LIBS exitance::gpu LABEL gl)

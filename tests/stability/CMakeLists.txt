add_executable(stability_test stability_test.cpp)
target_link_libraries(stability_test PRIVATE exitance_app exitance::gpu GTest::gtest GTest::gtest_main
  exitance_warnings)
target_compile_definitions(stability_test PRIVATE EXITANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(stability_test PROPERTIES LABELS slow DISCOVERY_TIMEOUT 60)

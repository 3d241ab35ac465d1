exitance_test(app_test SOURCES validation_test.cpp cli_test.cpp LIBS exitance_app LABEL slow)
add_dependencies(app_test exitance)

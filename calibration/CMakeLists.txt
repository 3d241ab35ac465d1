find_package(Ceres REQUIRED)
add_library(exitance_calibration src/fit.cpp)
add_library(exitance::calibration ALIAS exitance_calibration)
target_include_directories(exitance_calibration PUBLIC include)
target_link_libraries(exitance_calibration
  PUBLIC exitance::solver Eigen3::Eigen
  PRIVATE Ceres::ceres fmt::fmt exitance_warnings)

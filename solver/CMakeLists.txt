add_library(exitance_solver
  src/solve.cpp
  src/plan.cpp
  src/cpu_backend.cpp
  src/enclosure.cpp
  src/thermal.cpp
  src/viewfactors.cpp
)
add_library(exitance::solver ALIAS exitance_solver)
target_include_directories(exitance_solver PUBLIC include)
target_link_libraries(exitance_solver
  PUBLIC exitance::mesh glm::glm
  PRIVATE embree TBB::tbb fmt::fmt exitance_warnings)

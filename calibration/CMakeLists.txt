# Filled by a later issue; an empty interface target keeps the module map in place.
add_library(exitance_calibration INTERFACE)
add_library(exitance::calibration ALIAS exitance_calibration)

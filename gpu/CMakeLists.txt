# Filled by a later issue; an empty interface target keeps the module map in place.
add_library(exitance_gpu INTERFACE)
add_library(exitance::gpu ALIAS exitance_gpu)

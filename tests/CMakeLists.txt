# System tests: whole-pipeline round trips, golden frames and tool-level behaviour.
# (Unit tests live beside the code they test.)
add_subdirectory(support)
add_subdirectory(integration)
add_subdirectory(system)

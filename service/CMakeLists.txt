# The vision service. vision/ is the plain core library (OpenCV + Eigen only); sim/ and replay/
# are frame sources with ground truth; baseline/ is the paper's chain to measure against;
# tools/ holds the thin binaries.
add_subdirectory(vision)
add_subdirectory(replay)
add_subdirectory(sim)
add_subdirectory(baseline)
add_subdirectory(tools)

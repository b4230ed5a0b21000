# The vision service. vision/ is the plain core library (OpenCV + Eigen only); sim/ and replay/
# are frame sources with ground truth; tools/ holds the thin binaries.
add_subdirectory(vision)
add_subdirectory(replay)
add_subdirectory(sim)
add_subdirectory(tools)

# The vision service. vision/ is the plain core library (OpenCV + Eigen only); sim/ and replay/
# are frame sources with ground truth; baseline/ is the paper's chain to measure against;
# dds/ the DDS types and publisher; channels/ the Foxglove/MCAP channel table; app/ the service's config, sources and frame slot; runtime/
# its threads; body/ the vehicle body's pose and velocity from the camera fix; calib/ the
# chessboard calibration; plan/ where over a site a fix is possible (irpos-site); mcap/ the MCAP file writer (--record-mcap); yaml/ the config-file reader (the CAN bridge uses it too); common/ what every reader of outside input shares (bounded regular files, the
# calibration pre-scan, cut messages, stop signals); tools/ holds the thin binaries
# (irpos-service and irpos-calibrate among them).
add_subdirectory(common)
add_subdirectory(yaml)
add_subdirectory(vision)
add_subdirectory(body)
add_subdirectory(dds)
add_subdirectory(dds/security)
add_subdirectory(dds/settings)
add_subdirectory(channels)
add_subdirectory(replay)
add_subdirectory(mcap)
add_subdirectory(sim)
add_subdirectory(baseline)
add_subdirectory(plan)
add_subdirectory(app)
add_subdirectory(runtime)
add_subdirectory(calib)
add_subdirectory(tools)

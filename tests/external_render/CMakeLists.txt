# Frames of an independent renderer (README.md here): rendered at test time by xrender.py
# (Python 3 + numpy, Debian's python3-numpy; nothing of service/sim), scored by irpos-eval.
# ctest label: integration.
#
# Debian's python3 (where python3-numpy installs), not whatever python3 comes first on PATH.
find_program(IRPOS_NUMPY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT IRPOS_NUMPY_PYTHON)
  find_program(IRPOS_NUMPY_PYTHON NAMES python3)
endif()
execute_process(COMMAND ${IRPOS_NUMPY_PYTHON} -c "import numpy"
  RESULT_VARIABLE irpos_numpy_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT irpos_numpy_rc EQUAL 0)
  message(WARNING "external_render tests off: ${IRPOS_NUMPY_PYTHON} has no numpy "
    "(scripts/install-deps.sh installs python3-numpy)")
  return()
endif()

set(xr ${CMAKE_CURRENT_SOURCE_DIR})
set(xr_out ${CMAKE_CURRENT_BINARY_DIR})

# The renderer's own checks (PNG round trip, camera model, calibration file, truth rules).
add_test(NAME external_render_unit
  COMMAND ${IRPOS_NUMPY_PYTHON} ${xr}/xrender_test.py)
set_tests_properties(external_render_unit PROPERTIES LABELS integration)

# irpos on rendered frames, tracking on, with the photometry learned on the installation's
# calibration flight flown with the blinds down: its first 140 frames, every 2nd (1.2 m out to
# ~14 m), rendered once by a fixture.
set(xr_root ${xr_out}/frames)
add_test(NAME external_render_calibration_flight
  COMMAND ${IRPOS_NUMPY_PYTHON} ${xr}/xrender.py --out ${xr_root} --seed 3 -q
    --flight calibration_blinds --frames 140 --stride 2)
set_tests_properties(external_render_calibration_flight PROPERTIES
  LABELS integration FIXTURES_SETUP external_render_calibration)
set(xr_score ${IRPOS_NUMPY_PYTHON} ${xr}/score.py --eval $<TARGET_FILE:irpos-eval> --render
  --root ${xr_root} --seed 3 --calibration-flight calibration_blinds)

# Strict: flights where irpos gave no wrong fix on the renders of docs/accuracy.md ("Frames of an
# independent renderer": close_pairs_blinds at seeds 1 and 7, fast_turns_blinds at seed 1) and
# here at seed 3: any wrong fix fails. (With the photometry unlearned, 110 calibration frames,
# close_pairs_blinds gave 13 wrong fixes here: FINDINGS.md F4.)
add_test(NAME external_render_strict
  COMMAND ${xr_score} --lab blinds --suffix _blinds --folders close_pairs fast_turns
    --frames 30 --stride 4 --strict close_pairs fast_turns --dump-prefix ${xr_root}/strict)
# The same flight before anything is learned (FINDINGS.md F4: a merged A+B blob, LED C and a
# ceiling spot gave 13 wrong fixes in these 30 frames; 0 since the size-irradiance and merged-pair
# rules, docs/vision.md "Plausibility"). Its own folder (suffix), so it can run beside the above.
add_test(NAME external_render_strict_unlearned
  COMMAND ${xr_score} --unlearned --lab blinds --suffix _blinds_unlearned --folders close_pairs
    --frames 30 --stride 4 --strict close_pairs --dump-prefix ${xr_root}/unlearned)
# The sunny lab (FINDINGS.md F3: sunlit window panes of both windows taken for the LEDs at
# 1-2 m, with the vehicle's attitude given): 7 wrong fixes at ec1b203, 1 at 992d45f, 0 since the
# learned LED shape (docs/vision.md, "Learned photometry", Shape). Strict now: any wrong fix fails.
add_test(NAME external_render_sunny_known
  COMMAND ${xr_score} --lab sunny --folders close_pairs --frames 40 --stride 2
    --eval-arg=--imu-sigma-deg --eval-arg=0.5 --strict close_pairs --dump-prefix ${xr_root}/sunny)
set_tests_properties(external_render_strict external_render_strict_unlearned
  external_render_sunny_known PROPERTIES
  LABELS integration FIXTURES_REQUIRED external_render_calibration)

# irpos-eval: accuracy and reliability figures. The evaluation itself is a library so that the
# accuracy tests run the same code.
add_library(irpos_eval evaluation.cpp body_track.cpp handover.cpp)
target_include_directories(irpos_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irpos_eval
  PUBLIC irpos_vision irpos_body
  PRIVATE irpos_common irpos_sim irpos_replay nlohmann_json::nlohmann_json irpos_warnings)

add_executable(irpos-eval main.cpp)
target_link_libraries(irpos-eval
  PRIVATE irpos_eval irpos_baseline irpos_sim irpos_replay irpos_tool_progress CLI11::CLI11
  irpos_warnings)
install(TARGETS irpos-eval)  # cmake --install: <prefix>/bin (the Docker image, docker/)

# The executable: command line, wiring, nothing else.
add_executable(handover-studio
  main.cpp
  context.cpp
  cmd_params.cpp
  cmd_model.cpp
  cmd_sim.cpp
  cmd_snapshot.cpp
  session.cpp
  live_session.cpp
  stream.cpp
  gui.cpp
  eval_common.cpp
  cmd_eval_tracking.cpp
  cmd_eval_otp.cpp
  cmd_predict.cpp
  cmd_reach_map.cpp
  cmd_eval_transfer.cpp
  evaluate.cpp
  cmd_evaluate.cpp
  progress.cpp
  cmd_serve.cpp
  cmd_bench_mqtt.cpp
  cmd_anchor.cpp
  cmd_bag.cpp
  cmd_record.cpp
)
find_package(glfw3 REQUIRED)
find_package(PahoMqttCpp REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
target_link_libraries(handover-studio PRIVATE hs::core hs::viz hs::mr hs_bench_cases PahoMqttCpp::paho-mqttpp3 nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog glfw
                                              PkgConfig::IMGUI Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(handover-studio PRIVATE HS_DEFAULT_ASSET_ROOT="${PROJECT_SOURCE_DIR}")
hs_warnings(handover-studio)

# hs_mr: the Scene over MQTT (Eclipse Paho C++), topic schema, encoders/decoders, anchoring, access.
find_package(PahoMqttCpp REQUIRED)
add_library(hs_mr
  src/topics.cpp
  src/codec.cpp
  src/settings.cpp
  src/http_server.cpp
  src/bridge.cpp
)
add_library(hs::mr ALIAS hs_mr)
target_include_directories(hs_mr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hs_mr PUBLIC hs::core PRIVATE PahoMqttCpp::paho-mqttpp3 nlohmann_json::nlohmann_json
                                                    spdlog::spdlog Threads::Threads)
hs_warnings(hs_mr)

# hs_mr: the Scene over MQTT (Eclipse Paho C++), topic schema, encoders/decoders, anchoring, access.
find_package(PahoMqttCpp REQUIRED)
# OpenCV's aruco module (libopencv-contrib-dev) detects the anchoring marker (anchor.cpp).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
add_library(hs_mr
  src/topics.cpp
  src/codec.cpp
  src/settings.cpp
  src/http_server.cpp
  src/bridge.cpp
  src/local_broker.cpp
  src/anchor.cpp
)
add_library(hs::mr ALIAS hs_mr)
target_include_directories(hs_mr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hs_mr PUBLIC hs::core PRIVATE PahoMqttCpp::paho-mqttpp3 nlohmann_json::nlohmann_json
                                                    spdlog::spdlog Threads::Threads)
target_link_libraries(hs_mr PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_aruco)
target_include_directories(hs_mr SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
hs_warnings(hs_mr)

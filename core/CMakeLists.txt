# hs_core: the handover stack and the simulator. No OpenGL, no MQTT, no window, no threads of its own.
add_library(hs_core
  src/common/error.cpp
  src/common/math.cpp
  src/params/schema.cpp
  src/params/yaml.cpp
  src/model/robot_model.cpp
  src/model/mesh_loader.cpp
  src/model/chain.cpp
  src/model/collision.cpp
  src/sim/scenario.cpp
  src/sim/jtc.cpp
  src/sim/sim_robot.cpp
  src/sim/human.cpp
  src/sim/raycast.cpp
  src/sim/depth_camera.cpp
  src/sim/detectors.cpp
  src/sim/world.cpp
  src/stack/scene_builder.cpp
)
add_library(hs::core ALIAS hs_core)
target_include_directories(hs_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hs_core
  PUBLIC Eigen3::Eigen hs::kdl
  PRIVATE urdfdom::urdfdom_model fcl assimp::assimp yaml-cpp tinyxml2 console_bridge)
hs_warnings(hs_core)

# hs_core: the handover stack and the simulator. No OpenGL, no MQTT, no window, no threads of its own.
add_library(hs_core
  src/common/error.cpp
  src/common/math.cpp
  src/common/text.cpp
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
  src/stack/perception_stage.cpp
  src/stack/prediction_stage.cpp
  src/stack/reach_trial.cpp
  src/stack/motion_stage.cpp
  src/stack/transfer_stage.cpp
  src/stack/gaze_stage.cpp
  src/stack/gesture_stage.cpp
  src/stack/handover_stack.cpp
  src/perception/self_filter.cpp
  src/perception/organized.cpp
  src/perception/pcl_stepper.cpp
  src/perception/hand_tracker.cpp
  src/perception/opencv_pose_detector.cpp
  src/prediction/otp.cpp
  src/motion/base_trajectory.cpp
  src/motion/adaption.cpp
  src/motion/arm_validity.cpp
  src/motion/reach.cpp
  src/motion/retreat.cpp
  src/transfer/filters.cpp
  src/transfer/force_trigger.cpp
  src/transfer/load_trigger.cpp
  src/transfer/visual_trigger.cpp
  src/transfer/transfer.cpp
  src/gaze/gaze.cpp
  src/gaze/head_controller.cpp
  src/gesture/gestures.cpp
  src/behavior/behavior.cpp
  src/io/annotation.cpp
  src/io/bag.cpp
  src/io/recording.cpp
  src/io/ros_messages.cpp
  src/io/csv.cpp
)
add_library(hs::core ALIAS hs_core)
target_include_directories(hs_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hs_core
  PUBLIC Eigen3::Eigen hs::kdl
  PRIVATE urdfdom::urdfdom_model fcl assimp::assimp yaml-cpp tinyxml2 console_bridge)
# rosbag and the ROS message headers only inside src/io/
target_link_libraries(hs_core PRIVATE hs::rosbag)
# PCL only inside src/perception/pcl_stepper.cpp (its headers cost ~7 s and 0.7 GB per unit)
find_package(PCL REQUIRED COMPONENTS common kdtree search features)
target_include_directories(hs_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(hs_core PRIVATE ${PCL_LIBRARIES})
# OpenCV DNN for the optional keypoint backend (the imported targets bring its headers as SYSTEM)
find_package(OpenCV REQUIRED COMPONENTS core imgproc dnn)
target_link_libraries(hs_core PRIVATE opencv_core opencv_imgproc opencv_dnn)
# OMPL only inside src/motion/retreat.cpp (its CMake config gives variables only)
find_package(ompl REQUIRED)
target_include_directories(hs_core SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(hs_core PRIVATE ${OMPL_LIBRARIES})
hs_warnings(hs_core)

# ---- the shared trajectory check (simulator and live robot) and HS_WITH_ROS ------------------------
target_sources(hs_core PRIVATE src/model/trajectory_check.cpp)
if(HS_WITH_ROS)
  # roscpp only inside src/io/ros_robot.cpp; HS_WITH_ROS=1 lets app code offer the live source
  target_sources(hs_core PRIVATE src/io/ros_robot.cpp)
  target_compile_definitions(hs_core PUBLIC HS_WITH_ROS=1)
  target_link_libraries(hs_core PRIVATE hs::roscpp spdlog::spdlog)
endif()
# ---- end HS_WITH_ROS ---------------------------------------------------------------------------------

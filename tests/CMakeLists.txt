find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable: hs_test_suite(NAME LIBS lib... SOURCES file... [LABELS label...]).
# Every suite knows the source tree (HS_SOURCE_DIR) and the test data folder (HS_TEST_DATA).
function(hs_test_suite name)
  cmake_parse_arguments(ARG "" "" "LIBS;SOURCES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE HS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  hs_warnings(${name})
  if(ARG_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Pure unit tests of core/, one folder per module.
hs_test_suite(hs_unit_tests LIBS hs::core SOURCES
  unit/common/math_test.cpp
  unit/params/registry_test.cpp
  unit/params/yaml_test.cpp
  unit/model/robot_model_test.cpp
  unit/model/chain_test.cpp
  unit/model/collision_test.cpp
  unit/prediction/otp_test.cpp
  unit/io/annotation_test.cpp
  unit/io/bag_test.cpp
  unit/io/csv_test.cpp
  unit/motion/base_trajectory_test.cpp
)

# Reaching and retreat: the adaption in the simulated robot, the planner from many start states.
hs_test_suite(hs_motion_tests LIBS hs::core SOURCES
  unit/motion/adaption_test.cpp
  unit/motion/reach_test.cpp
  unit/motion/retreat_test.cpp
)

# Transfer detection: filters, force and visual triggers, the transfer logic.
hs_test_suite(hs_transfer_tests LIBS hs::core SOURCES
  unit/transfer/filters_test.cpp
  unit/transfer/trigger_test.cpp
  unit/transfer/load_trigger_test.cpp
  unit/transfer/stack_test.cpp
)

# The simulator: slower tests of whole simulated stretches.
hs_test_suite(hs_sim_tests LIBS hs::core SOURCES
  unit/sim/jtc_test.cpp
  unit/sim/sim_robot_test.cpp
  unit/sim/world_test.cpp
  unit/sim/human_test.cpp
  unit/sim/scenario_test.cpp
)

# Perception: the hand tracker on simulated depth frames, the keypoint detector backend.
hs_test_suite(hs_perception_tests LIBS hs::core SOURCES
  unit/perception/tracker_test.cpp
  unit/perception/keypoint_detector_test.cpp
)

# The handover behaviour: the state machine on scripted inputs.
hs_test_suite(hs_behavior_tests LIBS hs::core SOURCES
  unit/behavior/behavior_test.cpp
)

# The behaviour in the whole stack against the simulator: the ten tasks, the arm choice, the
# regrasp, the emergency stop.
hs_test_suite(hs_stack_behavior_tests LIBS hs::core SOURCES
  unit/behavior/stack_behavior_test.cpp
)

# Gaze: the Table 6.1 pattern, the gaze relay, the head controller in the simulated robot.
hs_test_suite(hs_gaze_tests LIBS hs::core SOURCES
  unit/gaze/gaze_test.cpp
  unit/gaze/head_test.cpp
)

# Gestures: second-arm gestures, grabbing and readiness motions in the simulated robot.
hs_test_suite(hs_gesture_tests LIBS hs::core SOURCES
  unit/gesture/gesture_test.cpp
)

# viz/ and mr_bridge/ units; GL tests are named Gl* and skip without a context.
hs_test_suite(hs_viz_mr_tests LIBS hs::viz hs::mr SOURCES
  unit/viz/image_test.cpp
  unit/viz/offscreen_gl_test.cpp
  unit/viz/renderer_gl_test.cpp
  unit/viz/plot_test.cpp
  unit/mr/topics_test.cpp
)

# The studio window under a virtual display: opens, runs frames, edits a parameter through the
# panel, takes a screenshot that must not be blank (exit 1 otherwise).
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME GuiSmoke.UnderXvfb
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:handover-studio> gui --frames 40
                   --width 1280 --height 720 --no-vsync --screenshot ${CMAKE_CURRENT_BINARY_DIR}/gui_smoke.png
                   --set sim.camera.noise_k=0.004)
  set_tests_properties(GuiSmoke.UnderXvfb PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "parameter revision 1")
  # the studio replaying a recording made by `record` (the fixture): the transport panel, frames drawn
  add_test(NAME GuiSmoke.RecordForReplay
           COMMAND $<TARGET_FILE:handover-studio> record --duration 3 --out ${CMAKE_CURRENT_BINARY_DIR}/gui_replay.bag)
  set_tests_properties(GuiSmoke.RecordForReplay PROPERTIES FIXTURES_SETUP gui_replay_bag TIMEOUT 120)
  add_test(NAME GuiSmoke.ReplayUnderXvfb
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:handover-studio> gui --frames 40
                   --width 1280 --height 720 --no-vsync --recording ${CMAKE_CURRENT_BINARY_DIR}/gui_replay.bag
                   --screenshot ${CMAKE_CURRENT_BINARY_DIR}/gui_replay.png
                   --record ${CMAKE_CURRENT_BINARY_DIR}/gui_rerecorded.bag)
  set_tests_properties(GuiSmoke.ReplayUnderXvfb PROPERTIES FIXTURES_REQUIRED gui_replay_bag FIXTURES_SETUP gui_rerecorded_bag
                                                           TIMEOUT 300)
  # what the studio recorded while it replayed (gui --record) is a bag that reads, with joint states
  add_test(NAME GuiSmoke.StudioRecordingReads
           COMMAND $<TARGET_FILE:handover-studio> bag info ${CMAKE_CURRENT_BINARY_DIR}/gui_rerecorded.bag)
  set_tests_properties(GuiSmoke.StudioRecordingReads PROPERTIES FIXTURES_REQUIRED gui_rerecorded_bag TIMEOUT 60
                                                                PASS_REGULAR_EXPRESSION "/joint_states +sensor_msgs/JointState")
endif()

# The executable as a user runs it: exit codes and messages.
hs_test_suite(hs_cli_tests SOURCES integration/cli_test.cpp)
target_compile_definitions(hs_cli_tests PRIVATE HS_EXE="$<TARGET_FILE:handover-studio>")
target_link_libraries(hs_cli_tests PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(hs_cli_tests handover-studio)

# One trial of `evaluate` (app/evaluate.cpp) against the simulator: deterministic, its phase
# boundaries in order, its outcome consistent with where the object is.
hs_test_suite(hs_evaluate_tests LIBS hs::core SOURCES
  integration/evaluate_test.cpp
  ${PROJECT_SOURCE_DIR}/app/evaluate.cpp
  ${PROJECT_SOURCE_DIR}/app/session.cpp
)
target_include_directories(hs_evaluate_tests PRIVATE ${PROJECT_SOURCE_DIR}/app)

# Recordings (hs/io/recording.hpp) end to end: a simulated session recorded to a ROS 1 bag and
# replayed into a fresh stack (the same Scenes, the same decisions), other parameters, parameter
# edits, a bag written by Debian's python3 rosbag, broken bags.
hs_test_suite(hs_recording_tests LIBS hs::core SOURCES
  integration/recording_test.cpp
  ${PROJECT_SOURCE_DIR}/app/session.cpp
  ${PROJECT_SOURCE_DIR}/app/live_session.cpp
)
target_link_libraries(hs_recording_tests PRIVATE spdlog::spdlog)
target_include_directories(hs_recording_tests PRIVATE ${PROJECT_SOURCE_DIR}/app)

# mr_bridge/: the protocol's encoders and decoders, the validation of incoming messages, the
# publish queues, the connection settings and the HTTP asset server, all in memory.
hs_test_suite(hs_mr_tests LIBS hs::mr SOURCES unit/mr/codec_test.cpp)
target_link_libraries(hs_mr_tests PRIVATE nlohmann_json::nlohmann_json)

# mr_bridge/ against a real Mosquitto started by each test on a free loopback port (the
# repository's broker template, ACL and password script): the Scene reconstructed by a subscriber,
# retained topics, a broker restart, bad messages, access control.
find_program(MOSQUITTO_EXE mosquitto PATHS /usr/sbin)
if(MOSQUITTO_EXE)
  find_package(PahoMqttCpp REQUIRED)
  hs_test_suite(hs_mr_broker_tests LIBS hs::mr LABELS mqtt SOURCES
    integration/mr_broker_test.cpp
    ${PROJECT_SOURCE_DIR}/app/session.cpp
  )
  target_include_directories(hs_mr_broker_tests PRIVATE ${PROJECT_SOURCE_DIR}/app)
  target_link_libraries(hs_mr_broker_tests PRIVATE PahoMqttCpp::paho-mqttpp3 nlohmann_json::nlohmann_json)
  target_compile_definitions(hs_mr_broker_tests PRIVATE HS_EXE="$<TARGET_FILE:handover-studio>"
                                                       HS_MOSQUITTO="${MOSQUITTO_EXE}")
  add_dependencies(hs_mr_broker_tests handover-studio)
  if(XVFB_RUN)  # the studio window streaming (MrGui)
    target_compile_definitions(hs_mr_broker_tests PRIVATE HS_XVFB_RUN="${XVFB_RUN}")
  endif()
else()
  message(WARNING "mosquitto not found: the MQTT broker tests (hs_mr_broker_tests) are not built (apt install mosquitto)")
endif()

# mr_bridge/web_client/, the reference headset client (docs/web_client.md), under Node: its protocol
# module (topics, views, the cloud decoder) with Node's test runner, and the page end to end — the
# broker template on free loopback ports (MQTT + WebSockets), `serve` on the simulator serving the
# page, headless Chromium (Debian's, through playwright-core from `npm ci`, scripts/setup.sh) in the
# operator and the participant view; screenshots land in this build folder. `ctest -L mqtt` runs
# them with the broker tests.
find_program(NODE_EXE node)
find_program(CHROMIUM_EXE chromium PATHS /usr/bin)
set(HS_WEB_CLIENT_DIR ${PROJECT_SOURCE_DIR}/mr_bridge/web_client)
if(NODE_EXE)
  add_test(NAME hs_web_client_protocol COMMAND ${NODE_EXE} --test ${HS_WEB_CLIENT_DIR}/test/protocol.test.mjs)
  set_tests_properties(hs_web_client_protocol PROPERTIES LABELS "mqtt;web_client" TIMEOUT 60)
  if(MOSQUITTO_EXE AND CHROMIUM_EXE)
    add_test(NAME hs_web_client_test COMMAND ${NODE_EXE} ${HS_WEB_CLIENT_DIR}/test/web_client.test.mjs)
    set_tests_properties(hs_web_client_test PROPERTIES
      LABELS "mqtt;web_client" TIMEOUT 90 PROCESSORS 2
      ENVIRONMENT "HS_EXE=$<TARGET_FILE:handover-studio>;HS_SOURCE_DIR=${PROJECT_SOURCE_DIR};HS_OUT_DIR=${CMAKE_CURRENT_BINARY_DIR};HS_MOSQUITTO=${MOSQUITTO_EXE};HS_CHROMIUM=${CHROMIUM_EXE}")
  else()
    message(WARNING "mosquitto or chromium not found: the web client test (hs_web_client_test) is not run (scripts/setup.sh installs both)")
  endif()
else()
  message(WARNING "node not found: the web client tests are not run (apt install nodejs npm)")
endif()

# mr_bridge/ anchoring: synthetic headset camera images of an ArUco marker on the robot (OpenCV's
# aruco module draws and detects it), the recovered anchor, its file, the re-check, bad input.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs aruco)
hs_test_suite(hs_mr_anchor_tests LIBS hs::mr SOURCES unit/mr/anchor_test.cpp)
target_link_libraries(hs_mr_anchor_tests PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_aruco)
target_include_directories(hs_mr_anchor_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# ---- HS_WITH_ROS: the live robot source (core/src/io/ros_robot.cpp) against a real ROS master ----
# Each test starts Debian's rosmaster on a free loopback port and a fake robot (rospy,
# integration/fake_robot.py): joint states in, trajectories out, limits, the safe stop, no master.
# `ctest -L ros` runs them.
if(HS_WITH_ROS)
  find_program(ROSMASTER_EXE rosmaster PATHS /usr/bin)
  if(ROSMASTER_EXE AND EXISTS /usr/bin/python3)
    hs_test_suite(hs_ros_tests LIBS hs::core hs::mr LABELS ros SOURCES integration/ros_robot_test.cpp)
    target_link_libraries(hs_ros_tests PRIVATE spdlog::spdlog)
    target_compile_definitions(hs_ros_tests PRIVATE HS_ROSMASTER="${ROSMASTER_EXE}"
                                                    HS_FAKE_ROBOT="${CMAKE_CURRENT_SOURCE_DIR}/integration/fake_robot.py")
  else()
    message(WARNING "rosmaster not found: the live robot tests (hs_ros_tests) are not built (apt install ros-core python3-rospy)")
  endif()
endif()
# ---- end HS_WITH_ROS ---------------------------------------------------------------------------------

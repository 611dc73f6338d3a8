find_package(GTest REQUIRED)
include(GoogleTest)

# Pure unit tests of core/, one folder per module.
add_executable(hs_unit_tests
  unit/common/math_test.cpp
  unit/params/registry_test.cpp
  unit/params/yaml_test.cpp
  unit/model/robot_model_test.cpp
  unit/model/chain_test.cpp
  unit/model/collision_test.cpp
  unit/prediction/otp_test.cpp
  unit/io/csv_test.cpp
  unit/motion/base_trajectory_test.cpp
)
target_link_libraries(hs_unit_tests PRIVATE hs::core GTest::gtest GTest::gtest_main)
target_compile_definitions(hs_unit_tests PRIVATE HS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 HS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
hs_warnings(hs_unit_tests)
gtest_discover_tests(hs_unit_tests DISCOVERY_TIMEOUT 60)

# Reaching and retreat: the adaption in the simulated robot, the planner from many start states.
add_executable(hs_motion_tests
  unit/motion/adaption_test.cpp
  unit/motion/reach_test.cpp
  unit/motion/retreat_test.cpp
)
target_link_libraries(hs_motion_tests PRIVATE hs::core GTest::gtest GTest::gtest_main)
target_compile_definitions(hs_motion_tests PRIVATE HS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hs_warnings(hs_motion_tests)
gtest_discover_tests(hs_motion_tests DISCOVERY_TIMEOUT 60)

# Transfer detection: filters, force and visual triggers, the transfer logic.
add_executable(hs_transfer_tests
  unit/transfer/filters_test.cpp
  unit/transfer/trigger_test.cpp
  unit/transfer/stack_test.cpp
)
target_link_libraries(hs_transfer_tests PRIVATE hs::core GTest::gtest GTest::gtest_main)
target_compile_definitions(hs_transfer_tests PRIVATE HS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hs_warnings(hs_transfer_tests)
gtest_discover_tests(hs_transfer_tests DISCOVERY_TIMEOUT 60)

# The simulator: slower tests of whole simulated stretches.
add_executable(hs_sim_tests
  unit/sim/jtc_test.cpp
  unit/sim/sim_robot_test.cpp
  unit/sim/world_test.cpp
  unit/sim/human_test.cpp
  unit/sim/scenario_test.cpp
)
target_link_libraries(hs_sim_tests PRIVATE hs::core GTest::gtest GTest::gtest_main)
target_compile_definitions(hs_sim_tests PRIVATE HS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hs_warnings(hs_sim_tests)
gtest_discover_tests(hs_sim_tests DISCOVERY_TIMEOUT 60)

# Perception: the hand tracker on simulated depth frames, the keypoint detector backend.
add_executable(hs_perception_tests
  unit/perception/tracker_test.cpp
  unit/perception/keypoint_detector_test.cpp
)
target_link_libraries(hs_perception_tests PRIVATE hs::core GTest::gtest GTest::gtest_main)
target_compile_definitions(hs_perception_tests PRIVATE HS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       HS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
hs_warnings(hs_perception_tests)
gtest_discover_tests(hs_perception_tests DISCOVERY_TIMEOUT 60)

# viz/ and mr_bridge/ units; GL tests are named Gl* and skip without a context.
add_executable(hs_viz_mr_tests
  unit/viz/image_test.cpp
  unit/viz/offscreen_gl_test.cpp
  unit/viz/renderer_gl_test.cpp
  unit/viz/plot_test.cpp
  unit/mr/topics_test.cpp
)
target_link_libraries(hs_viz_mr_tests PRIVATE hs::viz hs::mr GTest::gtest GTest::gtest_main)
target_compile_definitions(hs_viz_mr_tests PRIVATE HS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hs_warnings(hs_viz_mr_tests)
gtest_discover_tests(hs_viz_mr_tests DISCOVERY_TIMEOUT 60)

# The studio window under a virtual display: opens, runs frames, edits a parameter through the
# panel, takes a screenshot that must not be blank (exit 1 otherwise).
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME GuiSmoke.UnderXvfb
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:handover-studio> gui --frames 40
                   --width 1280 --height 720 --no-vsync --screenshot ${CMAKE_CURRENT_BINARY_DIR}/gui_smoke.png
                   --set sim.camera.noise_k=0.004)
  set_tests_properties(GuiSmoke.UnderXvfb PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "parameter revision 1")
endif()

# The executable as a user runs it: exit codes and messages.
add_executable(hs_cli_tests integration/cli_test.cpp)
target_link_libraries(hs_cli_tests PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(hs_cli_tests PRIVATE HS_EXE="$<TARGET_FILE:handover-studio>"
                                                HS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                HS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(hs_cli_tests handover-studio)
hs_warnings(hs_cli_tests)
gtest_discover_tests(hs_cli_tests DISCOVERY_TIMEOUT 60)

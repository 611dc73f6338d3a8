# Benchmark cases (Google Benchmark), shared by the hs_bench program and `handover-studio bench`.
find_package(benchmark REQUIRED)
add_library(hs_bench_cases OBJECT harness.cpp bench_model.cpp bench_sim.cpp bench_viz.cpp bench_perception.cpp bench_motion.cpp bench_transfer.cpp bench_prediction.cpp
            bench_recording.cpp)
target_link_libraries(hs_bench_cases PUBLIC hs::core hs::viz benchmark::benchmark PRIVATE fcl)
target_compile_definitions(hs_bench_cases PUBLIC HS_DEFAULT_ASSET_ROOT="${PROJECT_SOURCE_DIR}")
target_include_directories(hs_bench_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# the recording benchmark measures rosbag itself too, with core's message conversions
target_include_directories(hs_bench_cases PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(hs_bench_cases PRIVATE hs::rosbag)
hs_warnings(hs_bench_cases)

add_executable(hs_bench bench_main.cpp)
target_link_libraries(hs_bench PRIVATE hs_bench_cases)
hs_warnings(hs_bench)

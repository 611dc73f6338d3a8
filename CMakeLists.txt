cmake_minimum_required(VERSION 3.25)
project(handover_studio VERSION 0.1.0 LANGUAGES C CXX)

# Options only for optional backends.
option(HS_BUILD_TESTS "Build the GoogleTest suite" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HsDependencies)
include(HsTargets)

add_subdirectory(core)
add_subdirectory(viz)
add_subdirectory(mr_bridge)
add_subdirectory(bench)
add_subdirectory(app)
if(HS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# core/ is pure: fail the configure if anything reachable from hs_core links GL, GLFW or Paho.
hs_forbid_links(hs_core "GL;OpenGL;glfw;osmesa;paho;imgui")

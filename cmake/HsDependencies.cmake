# Every dependency is a Debian 12 package installed by scripts/setup.sh. See
# ../shared/spec/BUILD_NOTES.md for the names that work and the pitfalls avoided here.

# kdl_parser pulls in Debian's ROS 2 ament/pluginlib CMake code, which runs the first python3 on
# PATH; a pyenv python3 lacks ament_package. Pin Debian's interpreter.
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's python3 (ament/catkin CMake)")
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's python3 (ament/catkin CMake)")
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(kdl_parser REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(rosbag_storage REQUIRED)  # ROS 1 bags; works without a ROS environment
# the standard ROS 1 messages recordings are written in: header-only (their CMake configs want
# catkin, so only the headers are looked for)
foreach(header std_msgs/String.h sensor_msgs/PointCloud2.h geometry_msgs/WrenchStamped.h
               trajectory_msgs/JointTrajectory.h tf2_msgs/TFMessage.h)
  string(MAKE_C_IDENTIFIER "HS_MSG_${header}" var)
  find_path(${var} ${header})
  if(NOT ${var})
    message(FATAL_ERROR "ROS 1 message header ${header} not found: run scripts/setup.sh "
                        "(libstd-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev libtrajectory-msgs-dev libtf2-msgs-dev)")
  endif()
endforeach()

# Variable-only packages become one imported target each, their headers as SYSTEM includes.
function(hs_imported_from_vars name includes libs)
  add_library(${name} INTERFACE IMPORTED GLOBAL)
  set_target_properties(${name} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${includes}"
                                           INTERFACE_INCLUDE_DIRECTORIES "${includes}"
                                           INTERFACE_LINK_LIBRARIES "${libs}")
endfunction()
hs_imported_from_vars(hs::kdl "${orocos_kdl_INCLUDE_DIRS};${kdl_parser_INCLUDE_DIRS}"
                      "${kdl_parser_LIBRARIES};${orocos_kdl_LIBRARIES}")
hs_imported_from_vars(hs::rosbag "${rosbag_storage_INCLUDE_DIRS}" "${rosbag_storage_LIBRARIES}")

# ---- HS_WITH_ROS: the live robot source over ROS 1 (core/src/io/ros_robot.cpp) -------------------
# On by default when roscpp is there (libroscpp-dev); its headers and libraries reach hs_core only
# privately, through hs::roscpp. The message headers are plain headers in /usr/include.
find_package(roscpp QUIET)
option(HS_WITH_ROS "Build the live robot source over ROS 1 (needs roscpp)" ${roscpp_FOUND})
if(HS_WITH_ROS)
  if(NOT roscpp_FOUND)
    message(FATAL_ERROR "HS_WITH_ROS is ON but roscpp was not found (apt install libroscpp-dev, or -DHS_WITH_ROS=OFF)")
  endif()
  hs_imported_from_vars(hs::roscpp "${roscpp_INCLUDE_DIRS}" "${roscpp_LIBRARIES}")
endif()
# ---- end HS_WITH_ROS ---------------------------------------------------------------------------------

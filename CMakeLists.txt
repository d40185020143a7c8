cmake_minimum_required(VERSION 3.13)
project(uav_relay_planner)

# ---------------------------------------------------------------------------------------------
# Build settings
# ---------------------------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-Wall -Wextra)

# ---------------------------------------------------------------------------------------------
# Dependencies
# ---------------------------------------------------------------------------------------------
# ROS: the core library and the CLI need none of these; the ROS targets below (messages, nodes,
# the uav_relay_planner_ros library and the rostests) do.
find_package(catkin REQUIRED COMPONENTS
  roscpp std_msgs geometry_msgs nav_msgs trajectory_msgs visualization_msgs tf2_msgs tf2_ros
  actionlib actionlib_msgs message_generation)

find_package(Eigen3 REQUIRED)      # /usr/share/eigen3/cmake, target Eigen3::Eigen
find_package(yaml-cpp REQUIRED)    # imported target yaml-cpp
find_package(PkgConfig REQUIRED)
# Ipopt's headers need -DHAVE_CSTDDEF, which its pkg-config CFLAGS carry (IPOPT_CFLAGS_OTHER).
pkg_check_modules(IPOPT REQUIRED ipopt)
find_package(ompl REQUIRED)        # /usr/share/ompl/cmake
# OMPL lists /usr/include among its include dirs; passing it as an include path to g++ can break
# #include_next of the C library headers, so drop it (it is searched anyway).
set(UAV_RELAY_OMPL_INCLUDE_DIRS ${OMPL_INCLUDE_DIRS})
list(REMOVE_ITEM UAV_RELAY_OMPL_INCLUDE_DIRS /usr/include)
list(REMOVE_DUPLICATES UAV_RELAY_OMPL_INCLUDE_DIRS)

# ---------------------------------------------------------------------------------------------
# ROS interfaces
# ---------------------------------------------------------------------------------------------
add_message_files(DIRECTORY msg FILES EveEstimates.msg KeepOutZone.msg PlanIterate.msg PlanRequest.msg RelayPlan.msg RelayState.msg)
add_service_files(DIRECTORY srv FILES PlanRelay.srv Replan.srv)
add_action_files(DIRECTORY action FILES PlanRelay.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)

# ---------------------------------------------------------------------------------------------
# catkin package
# ---------------------------------------------------------------------------------------------
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES uav_relay_planner_core uav_relay_planner_ros
  CATKIN_DEPENDS roscpp message_runtime std_msgs geometry_msgs nav_msgs trajectory_msgs visualization_msgs
                 tf2_msgs tf2_ros actionlib actionlib_msgs
  DEPENDS EIGEN3
)

# catkin's include dirs hold /usr/include on Debian; as an -I path it breaks #include_next of the
# C library headers (see OMPL above), so drop it. The generated message headers are in the devel
# space. Only the ROS targets get these: the core library stays ROS-free.
set(UAV_RELAY_ROS_INCLUDE_DIRS ${catkin_INCLUDE_DIRS})
list(REMOVE_ITEM UAV_RELAY_ROS_INCLUDE_DIRS /usr/include)
list(REMOVE_DUPLICATES UAV_RELAY_ROS_INCLUDE_DIRS)
set(UAV_RELAY_MSG_INCLUDE_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Core library: the model, the evaluator, the solvers, YAML and output I/O. No ROS in it.
# Sources are in layer folders under src/core/ (README "Layout"); every .cpp there is built.
# ---------------------------------------------------------------------------------------------
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
add_library(uav_relay_planner_core ${CORE_SOURCES})
target_include_directories(uav_relay_planner_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Third-party headers as system headers: their warnings are not ours. PRIVATE: no public header
# includes Ipopt or OMPL, and Eigen's path reaches dependents through the Eigen3::Eigen target.
target_include_directories(uav_relay_planner_core SYSTEM PRIVATE
    ${EIGEN3_INCLUDE_DIRS}
    ${IPOPT_INCLUDE_DIRS}
    ${UAV_RELAY_OMPL_INCLUDE_DIRS}
)
target_compile_options(uav_relay_planner_core PUBLIC ${IPOPT_CFLAGS_OTHER})
find_package(Threads REQUIRED)  # multi-start runs its starts side by side
target_link_libraries(uav_relay_planner_core
  PUBLIC
    Eigen3::Eigen
    yaml-cpp
    ${IPOPT_LINK_LIBRARIES}
    ${OMPL_LIBRARIES}
    Threads::Threads
)

# ---------------------------------------------------------------------------------------------
# Command-line tools
# ---------------------------------------------------------------------------------------------
add_executable(relay_plan src/tools/relay_plan.cpp)
target_link_libraries(relay_plan uav_relay_planner_core)
set(UAV_RELAY_EXECUTABLES relay_plan)
add_executable(relay_campaign src/tools/relay_campaign.cpp)
target_link_libraries(relay_campaign uav_relay_planner_core)
list(APPEND UAV_RELAY_EXECUTABLES relay_campaign)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/tools/relay_bench.cpp")
  add_executable(relay_bench src/tools/relay_bench.cpp)
  target_link_libraries(relay_bench uav_relay_planner_core)
  list(APPEND UAV_RELAY_EXECUTABLES relay_bench)
endif()

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/tools/relay_fly.cpp")
  add_executable(relay_fly src/tools/relay_fly.cpp)
  target_link_libraries(relay_fly uav_relay_planner_core)
  list(APPEND UAV_RELAY_EXECUTABLES relay_fly)
endif()

# ---------------------------------------------------------------------------------------------
# ROS: conversions and the parameter loader (uav_relay_planner_ros), and the nodes
# ---------------------------------------------------------------------------------------------
# The ROS targets from here on (not the core library and the CLI above) see the ROS headers and
# the generated message headers, which only exist in the devel space.
include_directories(SYSTEM ${UAV_RELAY_ROS_INCLUDE_DIRS})
#catkin_lint: ignore_once external_directory
include_directories(${UAV_RELAY_MSG_INCLUDE_DIR})
add_library(uav_relay_planner_ros src/ros/conversions.cpp src/ros/markers.cpp src/ros/parameters.cpp src/ros/trajectory.cpp
  src/ros/replanner.cpp src/ros/setpoints.cpp src/ros/logger_services.cpp)
target_include_directories(uav_relay_planner_ros PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(uav_relay_planner_ros PUBLIC uav_relay_planner_core ${catkin_LIBRARIES})
# ~get_loggers / ~set_logger_level through log4cxx itself (logger_services.h): rosconsole's
# backend is log4cxx here, so this adds no new library to the process.
find_library(UAV_RELAY_LOG4CXX_LIBRARY log4cxx REQUIRED)
target_link_libraries(uav_relay_planner_ros PRIVATE ${UAV_RELAY_LOG4CXX_LIBRARY})
add_dependencies(uav_relay_planner_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

foreach(_node planner_node relay_sim_node demo_client)
  add_executable(${_node} src/ros/${_node}.cpp)
  target_link_libraries(${_node} uav_relay_planner_ros)
  add_dependencies(${_node} ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  list(APPEND UAV_RELAY_EXECUTABLES ${_node})
endforeach()

# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # Unit tests: one gtest executable, core library only (no roscpp, no master).
  # The test files must not define main(): gtest_main provides it.
  file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/*.cpp)
  if(CORE_TEST_SOURCES)
    catkin_add_gtest(core_tests ${CORE_TEST_SOURCES}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    if(TARGET core_tests)
      target_link_libraries(core_tests uav_relay_planner_core GTest::gtest_main)
      target_compile_definitions(core_tests PRIVATE
        UAV_RELAY_PLANNER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    endif()
  endif()

  # The relay_plan command line as a user runs it (exit codes, SIGINT, --out), in child processes.
  catkin_add_gtest(cli_tests test/cli/test_relay_plan_cli.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET cli_tests)
    target_link_libraries(cli_tests GTest::gtest_main)
    add_dependencies(cli_tests relay_plan relay_bench)
    target_compile_definitions(cli_tests PRIVATE
      UAV_RELAY_PLANNER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      RELAY_PLAN_BINARY="$<TARGET_FILE:relay_plan>"
      RELAY_BENCH_BINARY="$<TARGET_FILE:relay_bench>")
  endif()

  # relay_fly's command line: outputs and the flag-naming exit 2, in child processes.
  if(TARGET relay_fly)
    catkin_add_gtest(fly_cli_tests test/cli/test_relay_fly_cli.cpp
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    if(TARGET fly_cli_tests)
      target_link_libraries(fly_cli_tests GTest::gtest_main)
      add_dependencies(fly_cli_tests relay_fly)
      target_compile_definitions(fly_cli_tests PRIVATE
        UAV_RELAY_PLANNER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
        RELAY_FLY_BINARY="$<TARGET_FILE:relay_fly>")
    endif()
  endif()

  # ROS unit tests without a master: conversions and the parameter loader.
  catkin_add_gtest(ros_unit_tests test/ros/test_ros_unit.cpp test/ros/test_replanner_unit.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET ros_unit_tests)
    target_link_libraries(ros_unit_tests uav_relay_planner_ros GTest::gtest_main)
    target_compile_definitions(ros_unit_tests PRIVATE
      UAV_RELAY_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()

  # ROS integration tests (rostest): each .test starts a master, the nodes and one test client.
  # Their XML lands in test_results/ as well, and scripts/test counts it. Every <test> has a
  # time-limit, so nothing hangs.
  find_package(rostest REQUIRED)
  foreach(_t planner_service planner_action relay_sim service_torture replan setpoints closed_loop)
    add_rostest_gtest(${_t}_test test/ros/${_t}.test test/ros/test_${_t}.cpp)
    target_link_libraries(${_t}_test uav_relay_planner_ros GTest::gtest)
    target_compile_definitions(${_t}_test PRIVATE
      UAV_RELAY_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    add_dependencies(${_t}_test ${${PROJECT_NAME}_EXPORTED_TARGETS} planner_node relay_sim_node)
  endforeach()
  # Python client: the README's rosservice call, and planner_node refusing bad parameters.
  add_rostest(test/ros/readme_example.test DEPENDENCIES planner_node)
endif()

# ---------------------------------------------------------------------------------------------
# Install
# ---------------------------------------------------------------------------------------------
install(TARGETS uav_relay_planner_core uav_relay_planner_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS ${UAV_RELAY_EXECUTABLES}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# relay_sweep (issue 22: sweep specs, run here, on GNU parallel or as a Slurm array): a Python 3
# program beside relay_plan, so `rosrun uav_relay_planner relay_sweep` works from the devel and
# the install space and finds relay_plan next to itself.
catkin_install_python(PROGRAMS scripts/relay_sweep
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
foreach(_dir config launch)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_dir}")
    install(DIRECTORY ${_dir} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  endif()
endforeach()

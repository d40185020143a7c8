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
# ROS: the core library and the CLI need only catkin. When the ROS nodes arrive, extend this to
#   find_package(catkin REQUIRED COMPONENTS roscpp std_msgs geometry_msgs nav_msgs
#                visualization_msgs tf2_ros message_generation actionlib actionlib_msgs ...)
find_package(catkin REQUIRED)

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
# ROS interfaces (placeholder for a later issue)
# ---------------------------------------------------------------------------------------------
# add_message_files(DIRECTORY msg FILES ...)
# add_service_files(DIRECTORY srv FILES ...)
# add_action_files(DIRECTORY action FILES ...)
# generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)

# ---------------------------------------------------------------------------------------------
# catkin package
# ---------------------------------------------------------------------------------------------
# When the ROS nodes arrive add: CATKIN_DEPENDS roscpp message_runtime ...
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES uav_relay_planner_core
  DEPENDS EIGEN3
)

# ---------------------------------------------------------------------------------------------
# Core library: the model, the evaluator, the solvers, YAML and output I/O. No ROS in it.
# ---------------------------------------------------------------------------------------------
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
add_library(uav_relay_planner_core ${CORE_SOURCES})
target_include_directories(uav_relay_planner_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Third-party headers as system headers: their warnings are not ours.
target_include_directories(uav_relay_planner_core SYSTEM PUBLIC
    ${EIGEN3_INCLUDE_DIRS}
    ${IPOPT_INCLUDE_DIRS}
    ${UAV_RELAY_OMPL_INCLUDE_DIRS}
)
target_compile_options(uav_relay_planner_core PUBLIC ${IPOPT_CFLAGS_OTHER})
target_link_libraries(uav_relay_planner_core
  PUBLIC
    Eigen3::Eigen
    yaml-cpp
    ${IPOPT_LINK_LIBRARIES}
    ${OMPL_LIBRARIES}
)

# ---------------------------------------------------------------------------------------------
# Command-line tools
# ---------------------------------------------------------------------------------------------
add_executable(relay_plan src/tools/relay_plan.cpp)
target_link_libraries(relay_plan uav_relay_planner_core)
set(UAV_RELAY_EXECUTABLES relay_plan)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/relay_bench.cpp)
  add_executable(relay_bench src/tools/relay_bench.cpp)
  target_link_libraries(relay_bench uav_relay_planner_core)
  # Google Benchmark, when the benchmark uses it:
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    target_link_libraries(relay_bench benchmark::benchmark)
  endif()
  list(APPEND UAV_RELAY_EXECUTABLES relay_bench)
endif()

# ---------------------------------------------------------------------------------------------
# ROS nodes (placeholder for a later issue): src/ros/*.cpp, linking uav_relay_planner_core and
# ${catkin_LIBRARIES}, with add_dependencies(<node> ${${PROJECT_NAME}_EXPORTED_TARGETS}
# ${catkin_EXPORTED_TARGETS}) for the generated messages; append them to UAV_RELAY_EXECUTABLES.
# ---------------------------------------------------------------------------------------------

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

  # ROS integration tests (placeholder for a later issue):
  #   find_package(rostest REQUIRED)
  #   add_rostest_gtest(<name> test/ros/<name>.test test/ros/<name>.cpp)
  # Their XML lands in test_results/ as well, and scripts/test counts it.
endif()

# ---------------------------------------------------------------------------------------------
# Install
# ---------------------------------------------------------------------------------------------
install(TARGETS uav_relay_planner_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS ${UAV_RELAY_EXECUTABLES}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
foreach(_dir config launch)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir})
    install(DIRECTORY ${_dir} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  endif()
endforeach()

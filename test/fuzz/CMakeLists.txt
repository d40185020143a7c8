# libFuzzer targets (built by scripts/fuzz, outside catkin; not part of the package build).
#
#   fuzz_scenario_yaml   YAML text (+ --set overrides) -> load_scenario_string() -> Scenario + options
#   fuzz_plan_request    serialized PlanRelay request -> plan_input_from_request() (and _goal)
#   make_request_seeds   writes serialized PlanRelay requests (seeds for fuzz_plan_request)
#
# Configure with clang (CMAKE_CXX_COMPILER=clang++-14) and MSG_INCLUDE_DIR=<catkin ws>/devel/include
# (the generated message headers). Every source here and the core / ROS bridge sources are built
# with -fsanitize=address,undefined and libFuzzer coverage; system libraries (yaml-cpp, roscpp,
# Ipopt) are not instrumented.
cmake_minimum_required(VERSION 3.13)
project(uav_relay_planner_fuzz CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g")

set(MSG_INCLUDE_DIR "" CACHE PATH "the catkin devel space's include dir (generated message headers)")
if(NOT EXISTS "${MSG_INCLUDE_DIR}/uav_relay_planner/PlanRelay.h")
  message(FATAL_ERROR "MSG_INCLUDE_DIR='${MSG_INCLUDE_DIR}' holds no uav_relay_planner/PlanRelay.h; "
                      "build the catkin workspace first (bash scripts/build) and pass <ws>/devel/include")
endif()

get_filename_component(REPO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED ipopt)
find_package(ompl REQUIRED)
find_package(roscpp REQUIRED)
find_package(rosconsole REQUIRED)
find_package(roscpp_serialization REQUIRED)
find_package(rostime REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(nav_msgs REQUIRED)
find_package(visualization_msgs REQUIRED)
find_package(actionlib_msgs REQUIRED)

# /usr/include as an -I path breaks #include_next of the C library headers (see the package's
# CMakeLists.txt): drop it from the third-party include dirs.
set(THIRD_PARTY_INCLUDE_DIRS
  ${EIGEN3_INCLUDE_DIRS} ${IPOPT_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS}
  ${roscpp_INCLUDE_DIRS} ${rosconsole_INCLUDE_DIRS} ${roscpp_serialization_INCLUDE_DIRS}
  ${rostime_INCLUDE_DIRS} ${std_msgs_INCLUDE_DIRS} ${geometry_msgs_INCLUDE_DIRS}
  ${nav_msgs_INCLUDE_DIRS} ${visualization_msgs_INCLUDE_DIRS} ${actionlib_msgs_INCLUDE_DIRS})
list(REMOVE_ITEM THIRD_PARTY_INCLUDE_DIRS /usr/include)
list(REMOVE_DUPLICATES THIRD_PARTY_INCLUDE_DIRS)

set(SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The core library and the ROS bridge, instrumented for coverage (fuzzer-no-link). Static, so a
# target links only the objects it needs.
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${REPO_ROOT}/src/core/*.cpp)
add_library(fuzz_core STATIC ${CORE_SOURCES} ${REPO_ROOT}/src/ros/conversions.cpp
                             ${REPO_ROOT}/src/ros/parameters.cpp)
target_include_directories(fuzz_core PUBLIC ${REPO_ROOT}/include ${MSG_INCLUDE_DIR})
target_include_directories(fuzz_core SYSTEM PUBLIC ${THIRD_PARTY_INCLUDE_DIRS})
target_compile_options(fuzz_core PUBLIC ${IPOPT_CFLAGS_OTHER} ${SANITIZE_FLAGS})
target_compile_options(fuzz_core PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(fuzz_core PUBLIC ${SANITIZE_FLAGS})
target_link_libraries(fuzz_core PUBLIC
  yaml-cpp ${IPOPT_LINK_LIBRARIES} ${OMPL_LIBRARIES}
  ${roscpp_LIBRARIES} ${rosconsole_LIBRARIES} ${roscpp_serialization_LIBRARIES} ${rostime_LIBRARIES})

foreach(_t fuzz_scenario_yaml fuzz_plan_request)
  add_executable(${_t} ${_t}.cpp)
  target_compile_options(${_t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${_t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${_t} fuzz_core)
endforeach()

# The seed writer needs only the message headers and roscpp's serialization (no coverage).
add_executable(make_request_seeds make_request_seeds.cpp)
target_include_directories(make_request_seeds PRIVATE ${MSG_INCLUDE_DIR})
target_include_directories(make_request_seeds SYSTEM PRIVATE ${THIRD_PARTY_INCLUDE_DIRS})
target_compile_options(make_request_seeds PRIVATE ${SANITIZE_FLAGS})
target_link_options(make_request_seeds PRIVATE ${SANITIZE_FLAGS})
target_link_libraries(make_request_seeds ${roscpp_serialization_LIBRARIES} ${rostime_LIBRARIES})

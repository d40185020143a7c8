# The concurrency tests (test/unit/test_concurrency.cpp + src/core/*.cpp) under ThreadSanitizer,
# built by scripts/tsan outside catkin with clang. System libraries (Ipopt, MUMPS, OMPL,
# yaml-cpp, gtest) are not instrumented: TSan sees every access our code makes, including the
# LDL^T routines Ipopt calls back, but not Ipopt's own (README "Concurrency").
cmake_minimum_required(VERSION 3.13)
project(uav_relay_planner_tsan CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g")

get_filename_component(REPO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED ipopt)
find_package(ompl REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

set(THIRD_PARTY_INCLUDE_DIRS ${EIGEN3_INCLUDE_DIRS} ${IPOPT_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
list(REMOVE_ITEM THIRD_PARTY_INCLUDE_DIRS /usr/include)  # breaks #include_next (see CMakeLists.txt)
list(REMOVE_DUPLICATES THIRD_PARTY_INCLUDE_DIRS)

set(TSAN_FLAGS -fsanitize=thread -fno-omit-frame-pointer)

file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${REPO_ROOT}/src/core/*.cpp)
add_library(tsan_core STATIC ${CORE_SOURCES})
target_include_directories(tsan_core PUBLIC ${REPO_ROOT}/include)
target_include_directories(tsan_core SYSTEM PUBLIC ${THIRD_PARTY_INCLUDE_DIRS})
target_compile_options(tsan_core PUBLIC ${IPOPT_CFLAGS_OTHER} ${TSAN_FLAGS})
target_link_options(tsan_core PUBLIC ${TSAN_FLAGS})
target_link_libraries(tsan_core PUBLIC yaml-cpp ${IPOPT_LINK_LIBRARIES} ${OMPL_LIBRARIES} Threads::Threads)

add_executable(concurrency_tests_tsan ${REPO_ROOT}/test/unit/test_concurrency.cpp)
target_link_libraries(concurrency_tests_tsan tsan_core GTest::gtest_main)
target_compile_definitions(concurrency_tests_tsan PRIVATE UAV_RELAY_PLANNER_SOURCE_DIR="${REPO_ROOT}")

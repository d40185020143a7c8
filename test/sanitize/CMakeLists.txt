# The core unit tests (test/unit/*.cpp + src/core/*.cpp) under AddressSanitizer (with
# LeakSanitizer) and UndefinedBehaviorSanitizer, built by scripts/sanitize outside catkin.
# Any sanitizer report aborts the test executable (-fno-sanitize-recover=undefined). System
# libraries (Ipopt, MUMPS, yaml-cpp, OMPL, gtest) are not instrumented; lsan.supp would list the
# leaks that are theirs (none so far).
# With -DSANITIZE_MODE=thread (scripts/tsan) it builds the concurrency tests
# (test/unit/test_concurrency.cpp) under ThreadSanitizer instead: TSan sees every access our code
# makes, including the LDL^T routines Ipopt calls back, but not those inside the system libraries.
cmake_minimum_required(VERSION 3.13)
project(uav_relay_planner_sanitize CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(SANITIZE_OPT "-O1" CACHE STRING "optimisation level of the sanitizer build")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "${SANITIZE_OPT} -g")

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

set(SANITIZE_MODE "address" CACHE STRING "address (ASan + UBSan, every core test) or thread (TSan, the concurrency tests)")
if(SANITIZE_MODE STREQUAL "thread")
  set(SANITIZE_FLAGS -fsanitize=thread -fno-omit-frame-pointer)
  set(CORE_TEST_SOURCES ${REPO_ROOT}/test/unit/test_concurrency.cpp)
else()
  set(SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS ${REPO_ROOT}/test/unit/*.cpp)
endif()

file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${REPO_ROOT}/src/core/*.cpp)
add_library(asan_core STATIC ${CORE_SOURCES})
target_include_directories(asan_core PUBLIC ${REPO_ROOT}/include)
target_include_directories(asan_core SYSTEM PUBLIC ${THIRD_PARTY_INCLUDE_DIRS})
target_compile_options(asan_core PUBLIC ${IPOPT_CFLAGS_OTHER} ${SANITIZE_FLAGS} -Wall -Wextra)
target_link_options(asan_core PUBLIC ${SANITIZE_FLAGS})
target_link_libraries(asan_core PUBLIC yaml-cpp ${IPOPT_LINK_LIBRARIES} ${OMPL_LIBRARIES} Threads::Threads)

add_executable(core_tests_sanitized ${CORE_TEST_SOURCES})
target_link_libraries(core_tests_sanitized asan_core GTest::gtest_main)
target_compile_definitions(core_tests_sanitized PRIVATE UAV_RELAY_PLANNER_SOURCE_DIR="${REPO_ROOT}")

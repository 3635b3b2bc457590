cmake_minimum_required(VERSION 3.18)
project(safedoor VERSION 0.1.0 LANGUAGES CXX)

# C++17, warnings clean, Release unless told otherwise.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)

option(SAFEDOOR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SAFEDOOR_PYTHON "Build the Python extension and register the pytest suite" ON)
if(SAFEDOOR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(Threads REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(mujoco REQUIRED)
find_package(GTest REQUIRED)

enable_testing()
include(GoogleTest)

# safedoor_add_gtest(NAME SOURCES... LIBS ...): a gtest binary whose cases ctest runs one by one.
function(safedoor_add_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SAFEDOOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES ENVIRONMENT "SAFEDOOR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(components)
add_subdirectory(test)
add_subdirectory(bench)
if(SAFEDOOR_PYTHON)
  add_subdirectory(python)
endif()

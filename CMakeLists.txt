# Top-level build of the 360° stereo rig firmware: libraries, the `rig` tool, the daemon, tests.
cmake_minimum_required(VERSION 3.22)
project(stereo_rig VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RIG_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(RIG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIG_BUILD_TESTS "Build the tests" ON)
option(RIG_BUILD_BENCHMARKS "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra)
if(RIG_WERROR)
  add_compile_options(-Werror)
endif()
if(RIG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

# Sources include each other by path from the repository root: "pipeline/core/equirect.h".
include_directories(${CMAKE_CURRENT_SOURCE_DIR})

if(RIG_BUILD_TESTS)
  enable_testing()
endif()

include(cmake/ShippedModels.cmake)
add_subdirectory(pipeline)
add_subdirectory(calibration)
add_subdirectory(drivers)
add_subdirectory(firmware)
add_subdirectory(tools)
add_subdirectory(models)
if(RIG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
include(cmake/Packaging.cmake)

cmake_minimum_required(VERSION 3.20)
project(sinew VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SINEW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SINEW_BUILD_TESTS "Build the test suite" ON)
option(SINEW_BUILD_BENCH "Build the benchmark executable" ON)
option(SINEW_FUZZ "Build only the libFuzzer targets in fuzz/ and the engine libraries they need (clang)" OFF)

add_compile_options(-Wall -Wextra)
if(SINEW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/third_party)
include(third_party/dependencies.cmake)

# fuzzing: the engine with coverage, ASan and UBSan, and the fuzz targets; nothing else
if(SINEW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SINEW_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ (see fuzz/run.sh)")
  endif()
  # -O1 and line tables only: fast enough to fuzz, quick to build in CI, readable stacks
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(engine)
  add_subdirectory(fuzz)
  return()
endif()

add_subdirectory(engine)
add_subdirectory(app)
add_subdirectory(app/make_robots)
if(SINEW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SINEW_BUILD_BENCH)
  add_subdirectory(bench)
endif()

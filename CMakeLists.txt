cmake_minimum_required(VERSION 3.22)
project(vkgesture VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Vulkan REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
# Data-parallel training and clip lists over mpirun's ranks (parallel/); without MPI every
# command runs as one process.
# The C API from C++: MPI_CXX_SKIP_MPICXX leaves out the deprecated C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(VKG_MPI "Run as several ranks under mpirun (Open MPI)" ${MPI_CXX_FOUND})
if(VKG_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "VKG_MPI=ON but no MPI was found (Debian: libopenmpi-dev openmpi-bin)")
endif()

# Instrumented builds, each in its own build folder: VKG_FUZZ (clang: libFuzzer targets in
# tests/fuzz/, tools/fuzz.sh) and VKG_SANITIZE (ASan + UBSan, tools/test.sh --sanitize).
option(VKG_FUZZ "Build the libFuzzer targets (clang) with ASan and UBSan" OFF)
option(VKG_SANITIZE "Build everything with ASan and UBSan" OFF)
if(VKG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VKG_FUZZ=ON needs clang (CMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VKG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings as errors on the project's own code only; third-party headers come in as SYSTEM.
function(vkg_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wno-missing-field-initializers)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  vkg_batch_sources(${target})
endfunction()

include(cmake/BuildSpeed.cmake)
include(cmake/Shaders.cmake)

# Each module folder owns its CMakeLists.txt; the order follows the dependency direction.
include(CTest)
foreach(module shaders io parallel runtime nn audio body interchange speaker metrics synthetic gesture fitting render
               conformance pipeline)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(tools)

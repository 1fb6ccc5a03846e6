cmake_minimum_required(VERSION 3.18)
project(snaphover LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O3 without -march=native or -ffast-math: wheels must run on any x86-64 and results must be
# bit-identical for the same seed, so no reassociation of floating-point sums.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# Debian's split OpenCV -dev packages ship no CMake config: try it, then fall back to paths.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(NOT OpenCV_FOUND)
  find_path(OpenCV_INCLUDE_DIRS opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  set(OpenCV_LIBS)
  foreach(component core imgproc imgcodecs)
    find_library(OpenCV_${component}_LIBRARY opencv_${component} REQUIRED)
    list(APPEND OpenCV_LIBS ${OpenCV_${component}_LIBRARY})
  endforeach()
endif()

# OSMesa alone: linking libGL before it resolves gl* to GLVND stubs that silently do nothing.
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)

# The C++ core: every source below cpp/ except the bindings. One static library, so the
# Python module and any C++ test or benchmark link the same code.
file(GLOB_RECURSE SNAPHOVER_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/common/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/model/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/env/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/render/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/vision/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/control/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/sim/*.cpp)
add_library(snaphover_core STATIC ${SNAPHOVER_CORE_SOURCES})
target_include_directories(snaphover_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_include_directories(snaphover_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS} ${OSMESA_INCLUDE_DIR})
target_link_libraries(snaphover_core PUBLIC Eigen3::Eigen Threads::Threads ${OpenCV_LIBS} ${OSMESA_LIBRARY})
target_compile_options(snaphover_core PRIVATE -Wall -Wextra)

find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
file(GLOB SNAPHOVER_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/bindings/*.cpp)
pybind11_add_module(_core ${SNAPHOVER_BINDING_SOURCES})
target_link_libraries(_core PRIVATE snaphover_core)
install(TARGETS _core LIBRARY DESTINATION snaphover)

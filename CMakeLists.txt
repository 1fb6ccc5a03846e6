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
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(NOT OpenCV_FOUND)
  find_path(OpenCV_INCLUDE_DIRS opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  set(OpenCV_LIBS)
  foreach(component core imgproc)
    find_library(OpenCV_${component}_LIBRARY opencv_${component} REQUIRED)
    list(APPEND OpenCV_LIBS ${OpenCV_${component}_LIBRARY})
  endforeach()
endif()

# OpenGL backends (cpp/render/gl_context.hpp): each one whose header and library are found is
# built. Neither is linked: the renderer opens libOSMesa / libEGL at run time (RTLD_LOCAL) and
# calls GL through the function table its loader fills, because libOSMesa and a glvnd libGL /
# libOpenGL both export gl*, and whichever the linker puts first would take every GL call (glvnd's
# stubs do nothing under an OSMesa context). No libGL or libOpenGL is needed.
option(SNAPHOVER_OSMESA "Build the OSMesa backend (Debian: libosmesa6-dev)" ON)
option(SNAPHOVER_EGL "Build the EGL backend (Debian: libegl-dev, which brings GL/gl.h)" ON)
set(SNAPHOVER_GL_BACKENDS)
if(SNAPHOVER_OSMESA)
  find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
  find_library(OSMESA_LIBRARY OSMesa)
  if(OSMESA_INCLUDE_DIR AND OSMESA_LIBRARY)
    list(APPEND SNAPHOVER_GL_BACKENDS osmesa)
  endif()
endif()
if(SNAPHOVER_EGL)
  find_path(EGL_INCLUDE_DIR EGL/egl.h)
  find_path(GL_INCLUDE_DIR GL/gl.h)
  find_library(EGL_LIBRARY EGL)
  if(EGL_INCLUDE_DIR AND GL_INCLUDE_DIR AND EGL_LIBRARY)
    list(APPEND SNAPHOVER_GL_BACKENDS egl)
  endif()
endif()
if(NOT SNAPHOVER_GL_BACKENDS)
  message(STATUS "snaphover: no OpenGL backend found (enabled: SNAPHOVER_OSMESA=${SNAPHOVER_OSMESA}, "
    "SNAPHOVER_EGL=${SNAPHOVER_EGL}); the cpu backend renders. For the GL backends install "
    "`apt-get install libegl-dev libegl-mesa0 libgl1-mesa-dri` (EGL, llvmpipe or a GPU) or `apt-get install libosmesa6-dev` (OSMesa).")
endif()
set(SNAPHOVER_RENDER_BACKENDS cpu ${SNAPHOVER_GL_BACKENDS})
list(JOIN SNAPHOVER_RENDER_BACKENDS " " SNAPHOVER_RENDER_BACKENDS_TEXT)
message(STATUS "snaphover render backends: ${SNAPHOVER_RENDER_BACKENDS_TEXT}")

# The renderer (cpp/render/: the cpu backend always, the GL backends found above) is its own
# library, so that it can be built and tested alone (scripts/check_egl_only.sh builds it without
# OSMesa, and with no GL at all, with the render_smoke test below).
file(GLOB SNAPHOVER_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/render/*.cpp)
if(NOT SNAPHOVER_GL_BACKENDS)
  list(FILTER SNAPHOVER_RENDER_SOURCES EXCLUDE REGEX "/render/(gl_context|gl_ground)\\.cpp$")
endif()
if(NOT osmesa IN_LIST SNAPHOVER_GL_BACKENDS)
  list(FILTER SNAPHOVER_RENDER_SOURCES EXCLUDE REGEX "/render/osmesa_context\\.cpp$")
endif()
if(NOT egl IN_LIST SNAPHOVER_GL_BACKENDS)
  list(FILTER SNAPHOVER_RENDER_SOURCES EXCLUDE REGEX "/render/egl_context\\.cpp$")
endif()
add_library(snaphover_render STATIC ${SNAPHOVER_RENDER_SOURCES})
target_include_directories(snaphover_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_include_directories(snaphover_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(snaphover_render PUBLIC Eigen3::Eigen Threads::Threads ${OpenCV_LIBS} ${CMAKE_DL_LIBS})
if(osmesa IN_LIST SNAPHOVER_GL_BACKENDS)
  target_include_directories(snaphover_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
  target_compile_definitions(snaphover_render PRIVATE SNAPHOVER_HAVE_OSMESA)
endif()
if(egl IN_LIST SNAPHOVER_GL_BACKENDS)
  target_include_directories(snaphover_render SYSTEM PRIVATE ${EGL_INCLUDE_DIR})
  target_compile_definitions(snaphover_render PRIVATE SNAPHOVER_HAVE_EGL)
endif()
if(SNAPHOVER_GL_BACKENDS)
  target_compile_definitions(snaphover_render PRIVATE SNAPHOVER_HAVE_GL)
  if(GL_INCLUDE_DIR)
    target_include_directories(snaphover_render SYSTEM PRIVATE ${GL_INCLUDE_DIR})  # GL/gl.h: types, enums
  elseif(osmesa IN_LIST SNAPHOVER_GL_BACKENDS)
    target_include_directories(snaphover_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
  endif()
endif()
target_compile_options(snaphover_render PRIVATE -Wall -Wextra)
add_executable(render_smoke EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/render_smoke.cpp)
target_link_libraries(render_smoke PRIVATE snaphover_render)

# The C++ core: every other source below cpp/ except the bindings. One static library, so the
# Python module and any C++ test or benchmark link the same code.
file(GLOB_RECURSE SNAPHOVER_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/common/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/model/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/env/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/vision/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/control/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/sim/*.cpp)
add_library(snaphover_core STATIC ${SNAPHOVER_CORE_SOURCES})
target_include_directories(snaphover_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_link_libraries(snaphover_core PUBLIC snaphover_render)
target_compile_options(snaphover_core PRIVATE -Wall -Wextra)
# The version has one home, pyproject.toml: read it here for builds outside scikit-build too.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml SNAPHOVER_PYPROJECT)
string(REGEX MATCH "\nversion = \"([^\"]+)\"" _ "${SNAPHOVER_PYPROJECT}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "no version = \"...\" line in pyproject.toml")
endif()
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/common/version.cpp APPEND PROPERTY
             COMPILE_DEFINITIONS SNAPHOVER_VERSION="${CMAKE_MATCH_1}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml)

option(SNAPHOVER_PYTHON "Build the Python module (off: the C++ libraries only)" ON)
if(SNAPHOVER_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB SNAPHOVER_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/bindings/*.cpp)
  pybind11_add_module(_core ${SNAPHOVER_BINDING_SOURCES})
  target_link_libraries(_core PRIVATE snaphover_core)
  install(TARGETS _core LIBRARY DESTINATION snaphover)
endif()

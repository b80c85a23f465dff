cmake_minimum_required(VERSION 3.22)
project(linea VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LINEA_WERROR "Treat warnings in project code as errors (the project's own scripts and CI turn it on)" OFF)
option(LINEA_BUILD_TESTS "Build the test suite" ON)
option(LINEA_FUZZ "Build the libFuzzer targets (clang; ASan and UBSan everywhere): tools/fuzz.sh" OFF)
option(LINEA_SANITIZE "Build everything with ASan and UBSan (tools/sanitize.sh)" OFF)
option(LINEA_OSMESA "Build the OSMesa backend where OSMesa is installed (OFF: build as if it were absent; headless EGL then renders)" ON)

if(LINEA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LINEA_FUZZ needs clang (CXX=clang++); see tools/fuzz.sh")
  endif()
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LINEA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (all from Debian's packages; see README) ----
find_package(glm CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(glfw3 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# OSMesa where it is installed (Mesa 25 no longer ships it); without it, headless rendering goes
# through EGL (a GPU's device, or Mesa's surfaceless llvmpipe).
set(LINEA_HAVE_OSMESA OFF)
if(LINEA_OSMESA)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    set(LINEA_HAVE_OSMESA ON)
  endif()
endif()
if(LINEA_HAVE_OSMESA)
  message(STATUS "linea: headless backends OSMesa (the default) and EGL")
else()
  if(LINEA_OSMESA)
    set(LINEA_OSMESA_WHY "pkg-config finds no osmesa")
  else()
    set(LINEA_OSMESA_WHY "LINEA_OSMESA=OFF")
  endif()
  message(STATUS "linea: OSMesa not used (${LINEA_OSMESA_WHY}); headless rendering through EGL only")
endif()
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# OpenImageIO through pkg-config: Debian 12's CMake config for it fails unless the optional
# openimageio-tools and python3-imath are installed (it names their files), and it adds a
# missing /usr/include/opencv4.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO Imath)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
# libstb: the loader reads an image's size from its header (stbi_info_from_memory) before
# tinygltf decodes it; tinygltf itself links the same library.
find_library(STB_LIBRARY stb REQUIRED)
if(LINEA_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()

# Project warnings: only on our targets, never on the dependencies' headers.
add_library(linea_warnings INTERFACE)
target_compile_options(linea_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                -Wnon-virtual-dtor -Wno-missing-field-initializers)
if(LINEA_WERROR)
  target_compile_options(linea_warnings INTERFACE -Werror)
endif()

# ---- shaders: embedded into the binary so `linea` runs from anywhere ----
file(GLOB_RECURSE LINEA_SHADER_FILES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.vert
     ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.frag ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp)
set(LINEA_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${LINEA_EMBEDDED_SHADERS}
  COMMAND ${CMAKE_COMMAND} -DSHADER_ROOT=${CMAKE_CURRENT_SOURCE_DIR}/shaders
          -DOUTPUT=${LINEA_EMBEDDED_SHADERS} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${LINEA_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders")

# ---- libraries ----
# core: the model's math, no GL. Compiles shaders/lib/*.glsl as C++ (DESIGN.md section 5).
add_library(linea_core STATIC
  src/core/chebyshev.cpp
  src/core/light_buffer.cpp
  src/core/occluder_grid.cpp
  src/core/tile_lists.cpp
  src/core/reference.cpp
  src/core/reference_shading.cpp
  src/core/reference_visibility.cpp)
target_include_directories(linea_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                                             ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(linea_core PUBLIC glm::glm Threads::Threads PRIVATE linea_warnings)

# scene: scene model and loaders, no GL.
add_library(linea_scene STATIC
  src/scene/gltf_accessors.cpp
  src/scene/gltf_document.cpp
  src/scene/gltf_json.cpp
  src/scene/gltf_loader.cpp
  src/scene/gltf_writer.cpp
  src/scene/lamps.cpp
  src/scene/nff_loader.cpp
  src/scene/occluders.cpp
  src/scene/plane_strips.cpp
  src/scene/prisms.cpp
  src/scene/scene_defaults.cpp
  src/scene/scene_generators.cpp
  src/scene/shapes.cpp
  src/scene/walkthrough.cpp)
target_include_directories(linea_scene SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(linea_scene PUBLIC linea_core PRIVATE TinyGLTF::TinyGLTF ${STB_LIBRARY}
                      nlohmann_json::nlohmann_json linea_warnings)

# io: images in and out (OpenImageIO), written atomically.
add_library(linea_io STATIC src/io/image_io.cpp)
target_link_libraries(linea_io PUBLIC linea_core PRIVATE PkgConfig::OIIO linea_warnings)

# gpu: the only code that includes GL.
add_library(linea_gpu STATIC
  src/gpu/gl.cpp
  src/gpu/context.cpp
  src/gpu/egl_context.cpp
  src/gpu/egl_device_choice.cpp
  src/gpu/shader.cpp
  src/gpu/renderer.cpp
  src/gpu/window_context.cpp
  src/gpu/display.cpp
  ${LINEA_EMBEDDED_SHADERS})
target_include_directories(linea_gpu SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(linea_gpu PUBLIC linea_scene linea_core PRIVATE PkgConfig::EGL glfw
                      linea_warnings)
if(LINEA_HAVE_OSMESA)
  target_sources(linea_gpu PRIVATE src/gpu/osmesa_context.cpp)
  target_compile_definitions(linea_gpu PRIVATE LINEA_HAVE_OSMESA)
  target_link_libraries(linea_gpu PRIVATE PkgConfig::OSMESA)
endif()
# KHR_debug output by default in Debug builds (LINEA_GL_DEBUG=0/1 overrides at run time).
target_compile_definitions(linea_gpu PRIVATE $<$<CONFIG:Debug>:LINEA_GL_DEBUG_DEFAULT>)

# ---- the program ----
add_executable(linea
  src/apps/main.cpp
  src/apps/render_command.cpp
  src/apps/view_command.cpp
  src/apps/scene_setup.cpp
  src/apps/scene_command.cpp
  src/apps/bench_command.cpp
  src/apps/bench_suites.cpp
  src/apps/bench_emission.cpp
  src/apps/options.cpp)
target_link_libraries(linea PRIVATE linea_gpu linea_scene linea_io linea_core
                      nlohmann_json::nlohmann_json glfw linea_warnings)
# linea bench draws its plots with tools/plot-bench.sh of this source tree.
target_compile_definitions(linea PRIVATE LINEA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(linea PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(LINEA_FUZZ)
  foreach(target gltf nff)
    add_executable(${target}_fuzz tests/fuzz/${target}_fuzz.cpp)
    target_link_libraries(${target}_fuzz PRIVATE linea_scene)
    target_include_directories(${target}_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/tests)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    set_target_properties(${target}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  endforeach()
endif()

if(LINEA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

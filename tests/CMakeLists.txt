# One test executable per library, mirroring src/. Paths to the shared real inputs
# (../shared next to the checkout) and to the shipped models are compiled in.
get_filename_component(LINEA_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)
set(LINEA_TEST_DEFS LINEA_SHARED_DIR="${LINEA_SHARED_DIR}"
                    LINEA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                    LINEA_BINARY_DIR="${CMAKE_BINARY_DIR}"
                    LINEA_BINARY="$<TARGET_FILE:linea>")

include(GoogleTest)

function(linea_test name)
  cmake_parse_arguments(T "" "LOCK" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main linea_warnings)
  target_compile_definitions(${name} PRIVATE ${LINEA_TEST_DEFS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(T_LOCK)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}"
                         RESOURCE_LOCK ${T_LOCK})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

linea_test(core_tests
  SOURCES core/chebyshev_test.cpp core/linear_light_test.cpp core/reference_test.cpp
           core/visibility_test.cpp core/light_buffer_test.cpp core/occluder_grid_test.cpp
           core/extremes_test.cpp core/tile_lists_test.cpp core/light_buffer_programs_test.cpp
           core/safe_math_test.cpp
  LIBS linea_core LABELS core)

linea_test(scene_tests
  SOURCES scene/gltf_loader_test.cpp scene/scene_defaults_test.cpp scene/nff_loader_test.cpp
           scene/shapes_test.cpp scene/scene_generators_test.cpp scene/occluders_test.cpp
           scene/fuzz_regressions_test.cpp scene/walkthrough_test.cpp scene/lamps_test.cpp
           scene/plane_strips_test.cpp scene/prisms_test.cpp
  LIBS linea_scene LABELS scene)

linea_test(io_tests
  SOURCES io/image_io_test.cpp
  LIBS linea_io PkgConfig::OIIO LABELS io)

linea_test(gpu_tests
  SOURCES gpu/shared_math_gpu_test.cpp gpu/renderer_test.cpp gpu/display_test.cpp
          gpu/context_test.cpp
  LIBS linea_gpu linea_io LABELS gpu)

linea_test(apps_tests
  SOURCES apps/render_cli_test.cpp apps/shadow_cli_test.cpp apps/scene_cli_test.cpp
           apps/emission_cli_test.cpp
           apps/backend_cli_test.cpp apps/bench_cli_test.cpp apps/bad_content_cli_test.cpp
           apps/shader_stats_test.cpp
  LIBS linea_io linea_scene PkgConfig::OIIO LABELS apps)
add_dependencies(apps_tests linea)
# Whether the linea under test has OSMesa (a build with -DLINEA_OSMESA=OFF has only EGL).
target_compile_definitions(apps_tests PRIVATE LINEA_TEST_HAVE_OSMESA=$<BOOL:${LINEA_HAVE_OSMESA}>)

# linea view in a virtual display (xvfb-run): one at a time, as xvfb-run -a can pick the same
# display number for two runs started together.
linea_test(view_tests
  SOURCES apps/view_cli_test.cpp
  LIBS linea_io PkgConfig::OIIO LABELS apps LOCK xvfb)
add_dependencies(view_tests linea)

# Golden regression renders of every shipped scene (tests/golden/cases.txt); re-bless with
# tools/bless-goldens.sh.
linea_test(golden_tests
  SOURCES apps/golden_test.cpp
  LIBS linea_io PkgConfig::OIIO LABELS golden)
add_dependencies(golden_tests linea)

# A bounded run of the loaders' fuzzers (libFuzzer with ASan and UBSan, built with clang into
# build-fuzz/ by tools/fuzz.sh): 30 s each. The long run: tools/fuzz.sh 3600 4.
add_test(NAME fuzz_bounded COMMAND bash ${CMAKE_SOURCE_DIR}/tools/fuzz.sh 30
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(fuzz_bounded PROPERTIES LABELS fuzz TIMEOUT 900)

# Tests mirror the sources: tests/core/<subsystem>/ (no GL; io, dataset, render, physics, project,
# recon), tests/gpu (needs an OpenGL 4.5 context; label "gl"), tests/ui (label "ui"), tests/cli (the
# built binaries end to end; label "cli"). Each test file is picked up automatically (recursive glob). Benchmarks in tests/bench are
# built here but never run by ctest: scripts/bench.sh runs them.
find_package(GTest REQUIRED)
include(GoogleTest)

set(CINE_TEST_DEFINES
  CINE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CINE_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
  CINE_TEST_TMP_DIR="${CMAKE_BINARY_DIR}/test-tmp")

# cine::test::build_slowdown(): ASan+UBSan runs this suite about 3x slower than Release, TSan about
# 10x (rounded up here); only test_support.cpp sees the number, so changing it rebuilds one file.
set(CINE_BUILD_SLOWDOWN 1)
if(CINE_SANITIZE MATCHES "thread")
  set(CINE_BUILD_SLOWDOWN 20)
elseif(CINE_SANITIZE)
  set(CINE_BUILD_SLOWDOWN 5)
endif()
set_source_files_properties(support/test_support.cpp PROPERTIES COMPILE_DEFINITIONS CINE_BUILD_SLOWDOWN=${CINE_BUILD_SLOWDOWN})

function(cine_test_suite name label glob_dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${glob_dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${CINE_TEST_DEFINES})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  cine_warnings(${name})
  # The editor tests (ui) drive a real editor under Xvfb and take longest, 10-15x so under the
  # sanitizers: ctest starts tests of higher COST first, so in a fresh build (no cost data yet) they
  # do not start last and leave the other core idle at the end.
  set(cost 0)
  if(label STREQUAL "ui")
    set(cost 100)
  endif()
  # PRE_TEST: discovery happens when ctest runs, so a build never executes test binaries.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${label} COST ${cost}
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

cine_test_suite(cine_core_tests core core cine_core)
# The fuzzers' reader calls, so tests/core/io/fuzz_regression_test.cpp replays seeds and old crashes.
target_sources(cine_core_tests PRIVATE fuzz/fuzz_targets.cpp fuzz/fuzz_input.cpp)
target_link_libraries(cine_core_tests PRIVATE ZLIB::ZLIB zstd::libzstd_shared)  # spz_test.cpp gzips / zstds hand-made .spz files
cine_test_suite(cine_gpu_tests gl gpu cine_gpu)
cine_test_suite(cine_ui_tests ui ui cine_ui)
# The editor end-to-end test runs the built editor under Xvfb (skips without xvfb-run).
# The editor-vs-animate test (editor_brush_test.cpp) also runs the CLI on the session's saved project.
target_compile_definitions(cine_ui_tests PRIVATE CINE_EDITOR_BINARY="$<TARGET_FILE:cinesplat>"
                                                 CINE_CLI_BINARY="$<TARGET_FILE:cinesplat-cli>")
add_dependencies(cine_ui_tests cinesplat cinesplat-cli)
cine_test_suite(cine_cli_tests cli cli cine_gpu)
add_dependencies(cine_cli_tests cinesplat-cli)

set(CINE_BENCH_SOURCES "")
if(CINE_BUILD_BENCH)
  file(GLOB CINE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
endif()
foreach(src IN LISTS CINE_BENCH_SOURCES)
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(${stem} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${stem} PRIVATE ${CINE_TEST_DEFINES})
  target_link_libraries(${stem} PRIVATE cine_gpu)
  set_target_properties(${stem} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  cine_warnings(${stem})
endforeach()

# cinesplat-cli info / convert end to end (shell; skips when ../shared/data is absent).
add_test(NAME cli_info_convert
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/info_convert_test.sh $<TARGET_FILE:cinesplat-cli>
                 ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-tmp/cli_info_convert ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_info_convert PROPERTIES LABELS "cli" SKIP_RETURN_CODE 77)
add_test(NAME cli_reconstruct_eval
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/reconstruct_eval_test.sh $<TARGET_FILE:cinesplat-cli>
                 ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-tmp/cli_reconstruct_eval)
set_tests_properties(cli_reconstruct_eval PROPERTIES LABELS "cli" SKIP_RETURN_CODE 77 TIMEOUT 600)

# The lab's quick mode end to end (scripts/lab.sh --quick, docs/lab.md): JSON schema and every chart.
add_test(NAME cli_lab_quick
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/lab_test.sh $<TARGET_FILE:cinesplat-cli> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/test-tmp/cli_lab_quick)
set_tests_properties(cli_lab_quick PROPERTIES LABELS "cli" SKIP_RETURN_CODE 77 TIMEOUT 600)

# Interop: @playcanvas/splat-transform (npm) reads our PLY (skips without npm, network or shared data).
add_test(NAME interop_splat_transform
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_splat_transform.sh $<TARGET_FILE:cinesplat-cli>
                 ${CMAKE_SOURCE_DIR}/../shared/data ${CMAKE_BINARY_DIR}/test-tmp/splat_transform)
set_tests_properties(interop_splat_transform PROPERTIES LABELS "interop" SKIP_RETURN_CODE 77 TIMEOUT 600)

# libFuzzer targets, one per reader of outside data (scripts/fuzz.sh builds and runs them).
if(CINE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Include layering (docs/architecture.md): core never includes GL/ImGui/gpu/ui/app, gpu never ui/app,
# ui never app. The self-test plants one violation per rule in a scratch tree and expects each caught.
add_test(NAME layering COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_layering.sh ${CMAKE_SOURCE_DIR})
add_test(NAME layering_self_test COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_layering.sh --self-test)
set_tests_properties(layering layering_self_test PROPERTIES LABELS "core")

# Invariants stay checked in the builds CI tests: CINE_ASSERT, never <cassert>'s assert() (off in Release).
add_test(NAME no_bare_assert COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_asserts.sh ${CMAKE_SOURCE_DIR})
add_test(NAME no_bare_assert_self_test COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_asserts.sh --self-test)
set_tests_properties(no_bare_assert no_bare_assert_self_test PROPERTIES LABELS "core")

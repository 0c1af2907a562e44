# libFuzzer targets (clang only; scripts/fuzz.sh configures build-fuzz with -DCINE_BUILD_FUZZ=ON).
# One binary per reader, fuzz_<name>, built from fuzz_entry.cpp with that reader's function.
set(CINE_FUZZ_TARGETS ply splat spz ksplat colmap_bin colmap_txt transforms project trajectory image)
# The readers and what they use, not the whole of cine_core: the fuzz build then compiles half of
# the core (no renderer, clustering or trainer), which keeps CI's fuzz step short (the project
# reader needs the physics' parameter names and checks). A reader that comes to
# need another file fails to link here; add the file.
set(core ${CMAKE_SOURCE_DIR}/core/src)
file(GLOB CINE_FUZZ_CORE_SOURCES CONFIGURE_DEPENDS ${core}/io/*.cpp ${core}/dataset/*.cpp)
list(APPEND CINE_FUZZ_CORE_SOURCES ${core}/project/project.cpp ${core}/project/project_keys.cpp
     ${core}/project/param_table.cpp ${core}/project/trajectory_file.cpp ${core}/physics/fields.cpp
     ${core}/physics/loop.cpp ${core}/physics/sim.cpp ${core}/parallel.cpp ${core}/image.cpp ${core}/json_file.cpp
     ${core}/log.cpp ${core}/escape.cpp ${core}/scene.cpp ${core}/sh.cpp ${core}/camera.cpp ${core}/atomic_file.cpp)
add_library(cine_fuzz_core STATIC ${CINE_FUZZ_CORE_SOURCES})
target_include_directories(cine_fuzz_core PUBLIC ${CMAKE_SOURCE_DIR}/core/include PRIVATE ${core})
target_include_directories(cine_fuzz_core SYSTEM PUBLIC ${NANOFLANN_INCLUDE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(cine_fuzz_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads ${STB_LIBRARY} ZLIB::ZLIB
                      zstd::libzstd_shared)
target_compile_options(cine_fuzz_core PUBLIC -ffp-contract=off)
cine_warnings(cine_fuzz_core)
add_library(cine_fuzz_targets STATIC fuzz_targets.cpp fuzz_input.cpp)
target_link_libraries(cine_fuzz_targets PUBLIC cine_fuzz_core)
cine_warnings(cine_fuzz_targets)
foreach(name IN LISTS CINE_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_entry.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE CINE_FUZZ_TARGET=${name})
  target_link_libraries(fuzz_${name} PRIVATE cine_fuzz_targets)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  cine_warnings(fuzz_${name})
endforeach()
add_custom_target(cine_fuzzers)
set(fuzzers "")
foreach(name IN LISTS CINE_FUZZ_TARGETS)
  list(APPEND fuzzers fuzz_${name})
endforeach()
add_dependencies(cine_fuzzers ${fuzzers})

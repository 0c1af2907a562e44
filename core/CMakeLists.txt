# cine_core: scene model, I/O, CPU reference renderer, physics, reconstruction.
# Never sees OpenGL, a window or ImGui. One folder per subsystem (io, dataset, render, physics,
# project, recon) under include/cine/ and src/; new .cpp files are picked up automatically.
file(GLOB_RECURSE CINE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cine_core STATIC ${CINE_CORE_SOURCES})
target_include_directories(cine_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # private headers: "io/ply_format.h"
target_include_directories(cine_core SYSTEM PUBLIC ${NANOFLANN_INCLUDE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(cine_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE ${STB_LIBRARY} ZLIB::ZLIB zstd::libzstd_shared)
# Determinism: no fused multiply-add contraction, so results do not depend on what the compiler fuses.
target_compile_options(cine_core PUBLIC -ffp-contract=off)
cine_warnings(cine_core)

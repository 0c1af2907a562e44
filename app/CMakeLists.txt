# Thin mains over the core. The CLI's subcommands live one per file in cli/ and register themselves.
file(GLOB CINE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(cinesplat-cli ${CINE_CLI_SOURCES})
target_link_libraries(cinesplat-cli PRIVATE cine_gpu CLI11::CLI11)
cine_warnings(cinesplat-cli)

file(GLOB CINE_EDITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/editor/*.cpp)
add_executable(cinesplat ${CINE_EDITOR_SOURCES})
target_link_libraries(cinesplat PRIVATE cine_ui)
cine_warnings(cinesplat)

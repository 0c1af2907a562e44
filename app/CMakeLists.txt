# Thin mains over the core. Option parsing both mains share (colours, vectors, sizes) is one small
# library; the CLI's subcommands live one per file in cli/ and register themselves.
add_library(cine_app_args STATIC ${CMAKE_CURRENT_SOURCE_DIR}/common/arg_parse.cpp)
target_include_directories(cine_app_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(cine_app_args PUBLIC cine_core)
cine_warnings(cine_app_args)

file(GLOB CINE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(cinesplat-cli ${CINE_CLI_SOURCES})
target_link_libraries(cinesplat-cli PRIVATE cine_gpu cine_app_args CLI11::CLI11)
cine_warnings(cinesplat-cli)

file(GLOB CINE_EDITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/editor/*.cpp)
add_executable(cinesplat ${CINE_EDITOR_SOURCES})
target_link_libraries(cinesplat PRIVATE cine_ui cine_app_args CLI11::CLI11)
cine_warnings(cinesplat)

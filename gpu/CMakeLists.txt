# cine_gpu: OpenGL 4.5 core through a glad loader generated at build time, EGL headless and
# GLFW window contexts, the GPU splat renderer, video export. Shaders from shaders/ are embedded.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glfw3 3.3 REQUIRED)

# glad 2: generated offline (--reproducible uses the bundled spec instead of downloading it).
set(GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
set(GLAD_PYTHON /usr/bin/python3 CACHE FILEPATH "Python that has the glad module (Debian's python3-glad)")
add_custom_command(
  OUTPUT ${GLAD_DIR}/src/gl.c ${GLAD_DIR}/include/glad/gl.h
  COMMAND ${GLAD_PYTHON} -m glad --reproducible --quiet --api gl:core=4.5 --out-path ${GLAD_DIR} c
  COMMENT "Generating the glad OpenGL 4.5 core loader"
  VERBATIM)
add_library(cine_glad STATIC ${GLAD_DIR}/src/gl.c)
target_include_directories(cine_glad SYSTEM PUBLIC ${GLAD_DIR}/include)
set_target_properties(cine_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Shaders: every shaders/*.{glsl,comp,vert,frag} becomes a string in the binary (cine/gpu/shaders.h).
file(GLOB CINE_SHADER_FILES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/shaders/*.glsl ${CMAKE_SOURCE_DIR}/shaders/*.comp
     ${CMAKE_SOURCE_DIR}/shaders/*.vert ${CMAKE_SOURCE_DIR}/shaders/*.frag)
set(CINE_SHADERS_CPP ${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${CINE_SHADERS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${CINE_SHADERS_CPP} "-DFILES=${CINE_SHADER_FILES}"
          -P ${CMAKE_SOURCE_DIR}/scripts/embed_shaders.cmake
  DEPENDS ${CINE_SHADER_FILES} ${CMAKE_SOURCE_DIR}/scripts/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

file(GLOB_RECURSE CINE_GPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cine_gpu STATIC ${CINE_GPU_SOURCES} ${CINE_SHADERS_CPP})
target_include_directories(cine_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# libEGL is loaded at run time (dlopen) so a missing libEGL is a clear error; only its headers are used here.
target_link_libraries(cine_gpu PUBLIC cine_core cine_glad glfw ${CMAKE_DL_LIBS})
cine_warnings(cine_gpu)

# GCC 12 with -fsanitize=address at -O1 reports -Wmaybe-uninitialized inside libstdc++'s std::regex
# (bits/std_function.h) here, a false positive the GCC manual warns of under ASan; the plain build
# keeps the warning. Only this file uses <regex>.
if(CINE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/video_encoder.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

# cine_ui: Dear ImGui panels over explicit editor state. imgui comes from Debian (libimgui-dev);
# its GLFW and OpenGL 3 backends ship as sources and are compiled here.
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(IMGUI_LIBRARY imgui REQUIRED)
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH "imgui backend sources")
add_library(cine_imgui_backends STATIC
  ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(cine_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
# Debian builds imgui against the system stb_truetype, which lives in libstb.
target_link_libraries(cine_imgui_backends PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw)
# Never one unity source (CMAKE_UNITY_BUILD, the sanitizer builds): the GLFW backend's GL names clash
# with the OpenGL backend's own loader.
set_target_properties(cine_imgui_backends PROPERTIES UNITY_BUILD OFF)
# Debian's imgui 1.86 gl3w loader (imgui_impl_opengl3_loader.h) lists 54 GL names but declares
# `ptr[53]`, so load_procs writes ptr[53]: out of the array's bounds, inside the union (its struct has
# 54 members); fixed upstream in 1.87. The bounds check is off for this one third-party file only
# (a `bounds:` line in ubsan.supp did not silence it under GCC 12); our code keeps every check.
if(CINE_SANITIZE MATCHES "undefined")
  set_source_files_properties(${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=bounds)
endif()

file(GLOB_RECURSE CINE_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cine_ui STATIC ${CINE_UI_SOURCES})
target_include_directories(cine_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cine_ui PUBLIC cine_gpu cine_imgui_backends)
cine_warnings(cine_ui)

// cinesplat: the cinemagraph editor (GLFW window + Dear ImGui) over the same core as the CLI.
//   cinesplat [SCENE | PROJECT.cine.json] [--script FILE] [--screenshot out.png [--frames N]] ...
//   cinesplat --open-dataset DIR [--downscale N] [--iterations N | --time 10m]  (reconstruct, then edit the result)
// A thin loop over the stages of editor_session.h: panels (ui/) draw from the EditorState and return
// Actions, which are applied once a frame; the live preview (ui/loop_preview.h) re-simulates on a
// worker thread after every change and the viewport plays its loop. docs/editor.md describes the
// window; `--help` lists the options.
#include <glad/gl.h>
// glad first: it provides the GL declarations GLFW would otherwise pull from the system.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "cine/gpu/gl_context.h"
#include "editor_session.h"
#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif

using namespace cine::editor;

namespace {

#if defined(__SANITIZE_ADDRESS__)
// LeakSanitizer checks at exit, after GLFW has closed the GLX driver (Mesa's swrast_dri.so and
// libGLX_mesa): their caches would show as leaks from an "<unknown module>" that lsan.supp cannot
// name. dlopen with RTLD_NODELETE makes every library loaded by now stay loaded to the end, so
// LSan sees their names, as under EGL. Names are gathered first: no dlopen inside dl_iterate_phdr.
void keep_libraries_loaded() {
  std::vector<std::string> names;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* out) {
        if (info->dlpi_name && *info->dlpi_name) static_cast<std::vector<std::string>*>(out)->push_back(info->dlpi_name);
        return 0;
      },
      &names);
  for (const auto& name : names) dlopen(name.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}
#endif

// One frame: input, panels, the actions they asked for, then what follows from the changes.
std::optional<int> run_frame(EditorSession& s, cine::gpu::WindowGlContext& ctx) {
  if (auto code = stop_if_signalled(s)) return code;
  glfwPollEvents();
  if (ctx.should_close()) {  // the window's close button: ask when there are unsaved changes
    glfwSetWindowShouldClose(ctx.window(), GLFW_FALSE);
    (s.state.dirty() ? s.ui.confirm_quit : s.ui.quit) = true;
  }
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(ctx.window(), &fb_w, &fb_h);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  if (s.script) s.script->feed_input(ImGui::GetIO());
  ImGui::NewFrame();

  Actions actions;
  follow_preview(s, ImGui::GetIO());
  draw_panels(s, actions);
  follow_dataset_job(s, actions);
  viewport_input(s, fb_w, fb_h, actions);
  end_finished_gesture(s, actions);
  run_script(s, actions);
  cine::ui::apply_actions(s.state, actions);
  act_on_export(s);
  ImGui::Render();

  submit_changes(s);
  render_viewport(s);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fb_w, fb_h);
  const Eigen::Vector3f& bgc = s.state.doc.project.render.background;
  glClearColor(bgc.x() * 0.5f, bgc.y() * 0.5f, bgc.z() * 0.5f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  autosave_if_due(s);
  if (auto exit_code = finish_frame(s, fb_w, fb_h)) return exit_code;
  ctx.swap_buffers();
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  EditorSession s;
  int exit_code = 0;
  auto args = parse_editor_args(argc, argv, exit_code);
  if (!args) return exit_code;
  s.args = std::move(*args);
  if (auto error = open_session(s)) return error_exit(*error);
  install_stop_signals();

  cine::gpu::WindowOptions wo;
  wo.width = s.args.width, wo.height = s.args.height;
  wo.title = s.title = cine::ui::window_title(s.state);
  wo.vsync = s.args.screenshot.empty() && !s.script;
  auto window = cine::gpu::create_window_gl_context(wo);
  if (!window) return error_exit(window.message());
  auto& ctx = **window;

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
  ImGui_ImplGlfw_InitForOpenGL(ctx.window(), true);
  ImGui_ImplOpenGL3_Init("#version 450");
#if defined(__SANITIZE_ADDRESS__)
  keep_libraries_loaded();
#endif
  s.preview = std::make_unique<cine::ui::LoopPreview>();
  s.frame_view = std::make_unique<cine::ui::FrameView>();

  while (!s.ui.quit) {
    if (auto code = run_frame(s, ctx)) {
      exit_code = *code;
      break;
    }
  }
  print_playback_stats(s);
  if (!s.keep_autosave) cine::ui::remove_autosave(s.state);  // only a crash or a signal leaves one to recover
  s.preview.reset();
  s.export_job.reset();
  s.job.reset();         // cancels and waits; the scene so far is saved
  s.frame_view.reset();  // GL objects go before the context
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return exit_code;
}

// cinesplat: the cinemagraph editor (GLFW window + Dear ImGui) over the same core as the CLI.
//   cinesplat [SCENE | PROJECT.cine.json] [--script FILE] [--screenshot out.png [--frames N]] ...
//   cinesplat --open-dataset DIR [--downscale N] [--iterations N]  (reconstruct, then edit the result)
// A thin loop: panels (ui/) draw from the EditorState and return Actions, which are applied here;
// the live preview (ui/loop_preview.h) re-simulates on a worker thread after every change and the
// viewport plays its loop. docs/editor.md describes the window; `--help` lists the options.
#include <glad/gl.h>
// glad first: it provides the GL declarations GLFW would otherwise pull from the system.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <imgui_internal.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "cine/app/arg_parse.h"
#include "cine/gpu/gl_context.h"
#include "cine/image.h"
#include "cine/recon/training_job.h"
#include "cine/ui/document.h"
#include "cine/ui/editor_panels.h"
#include "cine/ui/export_dialog.h"
#include "cine/ui/export_job.h"
#include "cine/ui/field_handles.h"
#include "cine/ui/frame_view.h"
#include "cine/ui/loop_preview.h"
#include "cine/ui/orbit_controls.h"
#include "cine/ui/script.h"

namespace {

struct EditorArgs {
  std::string document, script, screenshot, size = "1280x800", up, dataset;
  int frames = 5, downscale = 4, iterations = 3000;
  bool no_recover = false, stats = false;
};

cine::Status save_back_buffer(const std::string& path, int w, int h) {
  std::vector<uint8_t> rgb(size_t(w) * h * 3);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  cine::Image img(w, h, 3);
  for (int y = 0; y < h; ++y)  // GL rows are bottom-up
    for (int x = 0; x < w * 3; ++x) img.pixels[size_t(y) * w * 3 + x] = rgb[size_t(h - 1 - y) * w * 3 + x] / 255.f;
  return cine::write_png(path, img);
}

int error_exit(const std::string& message) {
  std::fprintf(stderr, "cinesplat: error: %s\n", message.c_str());
  return 1;
}

// The viewport: the window between the side panels, below the menu and above the timeline.
struct ViewportRect {
  float x = 0, y = 0, w = 1, h = 1;
};
ViewportRect viewport_rect(int win_w, int win_h) {
  const float side = 340.f, top = ImGui::GetFrameHeight(), bottom = cine::ui::bottom_strip_height();
  return {side, top, std::max(1.f, win_w - 2 * side), std::max(1.f, win_h - top - bottom)};
}

// Everything the viewport picture depends on, to skip renders of an unchanged frame.
struct RenderKey {
  cine::Camera camera;
  uint64_t loop = 0;  // the playing loop's change id + 1 (0: no loop)
  const void* scene = nullptr;
  int frame = -1;
  Eigen::Vector3f background = Eigen::Vector3f::Zero();
  bool operator==(const RenderKey& o) const {
    return camera.width == o.camera.width && camera.height == o.camera.height && camera.fx == o.camera.fx &&
           camera.R == o.camera.R && camera.t == o.camera.t && loop == o.loop && scene == o.scene && frame == o.frame &&
           background == o.background;
  }
};

// The view part of a key (everything but the frame), for the frames the viewport keeps.
uint64_t view_hash(const RenderKey& k) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* p, size_t n) {
    for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<const unsigned char*>(p)[i]) * 1099511628211ull;
  };
  mix(&k.camera.width, sizeof(int)), mix(&k.camera.height, sizeof(int)), mix(&k.camera.fx, sizeof(float));
  mix(k.camera.R.data(), 9 * sizeof(float)), mix(k.camera.t.data(), 3 * sizeof(float));
  mix(&k.loop, sizeof(k.loop)), mix(&k.scene, sizeof(k.scene)), mix(k.background.data(), 3 * sizeof(float));
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  EditorArgs args;
  CLI::App app{"cinesplat: the cinemagraph editor (docs/editor.md)"};
  app.add_option("document", args.document, "a splat scene (.ply, .splat) or a project (.cine.json) to open");
  app.add_option("--script", args.script, "run the commands of FILE (docs/editor.md), then exit")->check(CLI::ExistingFile);
  app.add_option("--screenshot", args.screenshot, "after --frames frames, save the window to this PNG and exit");
  app.add_option("--frames", args.frames, "frames before --screenshot (default 5; the preview is waited for)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--size", args.size, "window size WxH (default 1280x800)");
  app.add_option("--up", args.up, "up axis x,y,z of the camera (default: the project's, else 0,0,1)");
  app.add_option("--open-dataset", args.dataset,
                 "reconstruct a scene from the posed images in DIR (File > Open dataset), then open it")
      ->check(CLI::ExistingPath);
  app.add_option("--downscale", args.downscale, "--open-dataset image downscale (default 4)")->check(CLI::Range(1, 64));
  app.add_option("--iterations", args.iterations, "--open-dataset training iterations (default 3000)")
      ->check(CLI::Range(1, 1000000));
  app.add_flag("--no-recover", args.no_recover, "do not offer to recover an autosave");
  app.add_flag("--stats", args.stats, "print each new loop's latency and, at exit, the playback frame rate");
  CLI11_PARSE(app, argc, argv);
  auto size = cine::args::parse_size(args.size);
  if (!size) return error_exit(size.message());

  cine::ui::EditorState state;
  cine::ui::UiState ui;
  state.recent_list = cine::ui::recent_files_path();
  state.view.viewport_w = size->first - 680, state.view.viewport_h = size->second - 140;
  std::unique_ptr<cine::ui::ScriptDriver> script;
  if (!args.script.empty()) {
    auto commands = cine::ui::read_script(args.script);
    if (!commands) return error_exit(commands.message());
    script = std::make_unique<cine::ui::ScriptDriver>(std::move(*commands));
    state.recent_list.clear();  // scripted sessions leave the user's recent files alone
  }
  if (!args.document.empty()) {
    cine::ui::open_path(args.document).apply(state);
    if (!state.has_document()) return error_exit(state.message.text);
    if (!args.up.empty()) {
      auto up = cine::args::parse_direction("--up", args.up);
      if (!up) return error_exit(up.message());
      cine::ui::frame_scene(state, up->normalized());
    }
  }
  if (!args.no_recover && !script && args.screenshot.empty()) ui.recovery = cine::ui::recovery_file(state.path);
  ui.recent = cine::ui::read_recent(state.recent_list);

  // Open dataset: the running reconstruction and the newest scene it published. While it runs the
  // viewport shows that scene forming; when it ends with a saved PLY, the PLY opens as a document.
  std::unique_ptr<cine::recon::TrainingJob> job;
  std::shared_ptr<const cine::SplatScene> forming;
  bool forming_framed = false, job_opened = false;
  std::string dataset_error;
  ui.dataset_form.downscale = args.downscale, ui.dataset_form.iterations = args.iterations;
  auto start_job = [&] {
    auto options = cine::ui::reconstruct_options(ui.dataset_form);
    if (!options) return void(dataset_error = options.message());
    dataset_error.clear();
    job.reset();  // a previous run's thread ends before the next starts
    job = std::make_unique<cine::recon::TrainingJob>(std::move(*options), cine::ui::output_path(ui.dataset_form));
    forming.reset(), forming_framed = false, job_opened = false;
  };
  // Export: the running (or last) export, or the reason the last Start was refused.
  std::unique_ptr<cine::ui::ExportJob> export_job;
  std::optional<cine::ui::ExportStatus> export_status;
  if (!args.dataset.empty()) {
    ui.dataset_form.dataset = args.dataset, ui.show_open_dataset = true;
    start_job();
    if (!dataset_error.empty()) return error_exit(dataset_error);
  }

  cine::gpu::WindowOptions wo;
  wo.width = size->first, wo.height = size->second;
  wo.title = cine::ui::window_title(state);
  wo.vsync = args.screenshot.empty() && !script;
  auto window = cine::gpu::create_window_gl_context(wo);
  if (!window) return error_exit(window.message());
  auto& ctx = **window;

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
  ImGui_ImplGlfw_InitForOpenGL(ctx.window(), true);
  ImGui_ImplOpenGL3_Init("#version 450");

  auto preview = std::make_unique<cine::ui::LoopPreview>();
  std::optional<cine::ui::PreviewLoop> playing;  // the loop the viewport plays
  uint64_t submitted = 0;                        // change_count last sent to the preview
  cine::SplatScene posed;                        // the playing loop's frame, posed
  auto frame_view = std::make_unique<cine::ui::FrameView>();
  RenderKey last_render;
  std::string title = wo.title;
  auto last_autosave = std::chrono::steady_clock::now();
  uint64_t autosaved_change = state.change_count;
  int frame_count = 0;
  int exit_code = 0;
  bool camera_moving = false;  // the camera changed last frame
  // --stats: loop frames shown while playing, over the wall time they took.
  long stats_frames = 0, stats_rendered = 0;
  double stats_render_ms = 0, stats_play_s = 0;
  bool first_frame_pending = false;  // a new loop whose first frame is not shown yet
  std::map<uint64_t, std::chrono::steady_clock::time_point> submit_time;

  while (!ui.quit) {
    glfwPollEvents();
    if (ctx.should_close()) {  // the window's close button: ask when there are unsaved changes
      glfwSetWindowShouldClose(ctx.window(), GLFW_FALSE);
      (state.dirty() ? ui.confirm_quit : ui.quit) = true;
    }
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(ctx.window(), &fb_w, &fb_h);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGuiIO& io = ImGui::GetIO();
    if (script) script->feed_input(io);
    ImGui::NewFrame();

    // The preview's newest loop replaces the playing one at the same frame.
    if (auto ready = preview->take_ready()) {
      playing = std::move(ready);
      posed = playing->cinemagraph->playback;
      first_frame_pending = true;
    }
    const cine::ui::PreviewStatus pstatus = preview->status();
    cine::ui::PreviewInfo info;
    info.status = pstatus;
    info.has_loop = playing.has_value();
    if (playing) {
      const cine::Cinemagraph& c = *playing->cinemagraph;
      info.frames = c.loop.frames, info.fps = c.loop.fps;
      info.clusters = c.model.cluster_count(), info.gaussians = c.scene.size();
      info.latency_s = playing->latency_s;
    }
    info.render_ms = frame_view->last_render_ms();
    info.ui_fps = io.Framerate;

    // Playback: the frame follows the clock at the loop's rate.
    if (info.frames > 0) {
      if (ui.play_time < 0) ui.play_time = ui.frame / info.fps;
      if (ui.playing) ui.play_time += io.DeltaTime;
      const double period = info.frames / info.fps;
      ui.play_time = std::fmod(ui.play_time, period);
      ui.frame = std::clamp(int(ui.play_time * info.fps), 0, info.frames - 1);
    }

    std::vector<cine::ui::Action> actions;
    auto take = [&](std::vector<cine::ui::Action> more) {
      for (auto& a : more) actions.push_back(std::move(a));
    };
    take(cine::ui::main_menu(state, ui));
    take(cine::ui::shortcuts(state, ui));
    take(cine::ui::parameter_panel(state, info));
    take(cine::ui::fields_panel(state, ui));
    take(cine::ui::timeline_panel(state, ui, info));
    take(cine::ui::dialogs(state, ui));

    // The Open-dataset panel and its job.
    cine::recon::TrainingProgress progress = job ? job->progress() : cine::recon::TrainingProgress{};
    if (ui.show_open_dataset || (job && !progress.finished())) {
      bool open = true;
      switch (cine::ui::reconstruct_panel(ui.dataset_form, job ? &progress : nullptr, dataset_error, &open)) {
        case cine::ui::ReconstructAction::start: start_job(); break;
        case cine::ui::ReconstructAction::cancel: job->cancel(); break;
        case cine::ui::ReconstructAction::none: break;
      }
      ui.show_open_dataset = open;
    }
    if (job) progress = job->progress();  // a job started above replaces the one read before the panel
    if (export_job) export_status = export_job->status();
    if (ui.show_export && state.has_document()) {
      if (!ui.export_form.filled) ui.export_form = cine::ui::export_form(state.doc.project);
      take(cine::ui::export_dialog(state, ui, export_status ? &*export_status : nullptr));
    }
    const bool job_running = job && !progress.finished();
    if (job_running) {
      if (auto snapshot = job->take_snapshot()) {
        forming = std::make_shared<const cine::SplatScene>(std::move(*snapshot));
        if (!forming_framed) {  // the first scene is framed, like an opened one
          const auto keep = state.scene;
          state.scene = forming;
          cine::ui::frame_scene(state, state.has_document() && keep ? state.doc.project.camera.up.normalized()
                                                                    : Eigen::Vector3f(0, 0, 1));
          state.scene = keep;
          forming_framed = true;
        }
      }
    } else if (job && !job_opened) {  // ended: whatever was trained is in the PLY (training_job.h)
      job_opened = true, forming.reset();
      if (std::filesystem::exists(job->output())) {
        actions.push_back(cine::ui::open_path(job->output()));
        const Eigen::Vector3f bg = progress.background;  // shown on what it was trained on
        actions.push_back(cine::ui::edit("Background of the reconstruction",
                                         [bg](cine::Project& p) { p.render.background = bg; }));
      } else {
        state.message = {progress.message, true};
      }
    }

    // Viewport: the picture, the handles over it, and the camera under the rest of the mouse.
    const ViewportRect rect = viewport_rect(fb_w, fb_h);
    state.view.viewport_w = int(rect.w), state.view.viewport_h = int(rect.h);
    // While the camera moves the picture renders at half the preview size, and refines when still.
    const float scale = camera_moving ? 0.5f * state.view.preview_scale : state.view.preview_scale;
    const int rw = std::max(16, int(rect.w * scale));
    const int rh = std::max(16, int(rect.h * scale));
    cine::ui::ViewProjection vp;
    vp.camera = state.view.orbit.camera(rw, rh);
    vp.origin = Eigen::Vector2f(rect.x, rect.y);
    vp.scale = rect.w / float(rw);
    ImDrawList* bg = ImGui::GetBackgroundDrawList();
    if (frame_view->texture())
      bg->AddImage(ImTextureID(intptr_t(frame_view->texture())), ImVec2(rect.x, rect.y),
                   ImVec2(rect.x + rect.w, rect.y + rect.h));
    const bool on_handle =
        cine::ui::viewport_handles(state, ui.hidden_fields, ui.drag, ui.next_gesture, vp, bg, actions);
    const bool in_view = io.MousePos.x >= rect.x && io.MousePos.x < rect.x + rect.w && io.MousePos.y >= rect.y &&
                         io.MousePos.y < rect.y + rect.h;
    const cine::ui::DepthAt depth_at = [&](const Eigen::Vector2f& w) {
      const Eigen::Vector2f px = (w - vp.origin) / vp.scale;  // continuous render coordinates
      return frame_view->depth_at(int(std::floor(px.x())), int(std::floor(px.y())));
    };
    const bool painting = cine::ui::paint_arrows(state, ui.arrow_tool && !on_handle, ui.stroke, vp, depth_at, in_view, bg, actions);
    // The freeze brush paints on the frame shown: the playing loop's, posed (playback order).
    const cine::ui::ShownSceneFn shown = [&]() -> cine::ui::ShownScene {
      if (!playing || playing->cinemagraph->scene.size() != state.scene->size()) return {state.scene.get(), nullptr};
      cine::pose_frame(*playing->cinemagraph, ui.frame, posed);
      return {&posed, &playing->cinemagraph->order.source};
    };
    const bool brushing = cine::ui::freeze_brush(state, ui.brush, ui.brush_stroke, shown, vp, depth_at,
                                                 in_view && !on_handle && !painting, bg, actions);
    if (!io.WantCaptureMouse && !on_handle && !painting && !brushing && in_view) {
      cine::ui::OrbitInput input;
      const bool pan = ImGui::IsMouseDown(ImGuiMouseButton_Middle) || (io.KeyShift && ImGui::IsMouseDown(ImGuiMouseButton_Left));
      if (pan) input.pan_dx = io.MouseDelta.x, input.pan_dy = io.MouseDelta.y, input.view_height = rect.h;
      else if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) input.drag_dx = io.MouseDelta.x, input.drag_dy = io.MouseDelta.y;
      input.wheel = io.MouseWheel;
      camera_moving = cine::ui::apply_orbit_input(state.view.orbit, input);
    } else {
      camera_moving = false;
    }
    // A drag ends when the mouse lets go of every widget and handle: the next edit is a new step.
    if (!ImGui::IsAnyItemActive() && !ui.drag.active && !ui.stroke.active && state.open_gesture != 0) actions.push_back(cine::ui::end_gesture());

    if (script) {
      cine::ui::ScriptDriver::Frame f;
      f.preview_settled = !pstatus.busy && submitted == state.change_count &&
                          ((playing && playing->change == submitted) || pstatus.error_change == submitted ||
                           !state.has_document()) &&
                          !job_running && (!job || job_opened);
      f.view = &vp;
      f.hidden_fields = ui.hidden_fields;
      f.export_status = export_status ? &*export_status : nullptr;
      take(script->step(state, ui, f));
    }
    cine::ui::apply_actions(state, actions);

    // Export Start / Cancel from the dialog or the script. The export renders the loop the viewport
    // plays, which must be the current document's; on the worker with the CPU renderer.
    if (ui.export_ask == cine::ui::ExportAsk::cancel && export_job) export_job->cancel();
    if (ui.export_ask == cine::ui::ExportAsk::start && !(export_status && !export_status->finished)) {
      auto refuse = [&](std::string why) { export_status = cine::ui::ExportStatus{true, false, 0, 0, -1, std::move(why)}; };
      if (!playing || playing->change != state.change_count) {
        refuse("The loop of the current settings is not ready yet; export when the preview has it.");
      } else if (auto request = cine::ui::export_request(*playing->cinemagraph, state.doc.project, ui.export_form);
                 !request) {
        refuse(request.message());
      } else {
        export_job.reset();
        export_job = std::make_unique<cine::ui::ExportJob>(playing->cinemagraph, std::move(*request));
        export_status = export_job->status();
      }
    }
    if (ui.export_ask != cine::ui::ExportAsk::none && export_status)
      std::fprintf(stderr, "cinesplat: export: %s\n", export_status->message.empty() ? "started" : export_status->message.c_str());
    ui.export_ask = cine::ui::ExportAsk::none;
    ImGui::Render();

    // A changed document goes to the preview; an opened one resets playback.
    if (state.has_document() && state.change_count != submitted) {
      if (playing && playing->cinemagraph->scene.size() != state.scene->size()) playing.reset();
      preview->submit(state.scene, state.doc.project, state.path.empty() ? state.scene_path : state.path,
                      state.change_count);
      submitted = state.change_count;
      submit_time[submitted] = std::chrono::steady_clock::now();
    }
    if (const std::string t = cine::ui::window_title(state); t != title) glfwSetWindowTitle(ctx.window(), t.c_str()), title = t;

    // The viewport picture for the next frame: the loop's frame, or the still scene before it.
    if (forming) {  // a reconstruction running: its newest scene, on the background it trains on
      RenderKey key{vp.camera, 0, forming.get(), -1, progress.background};
      if (!(key == last_render)) frame_view->render(*forming, vp.camera, key.background), last_render = key;
    } else if (state.has_document()) {
      RenderKey key{vp.camera, playing ? playing->change + 1 : 0, state.scene.get(), playing ? ui.frame : -1,
                    state.doc.project.render.background};
      if (!(key == last_render)) {
        if (playing && ui.playing) ++stats_frames;
        if (playing) {
          // Loop frames of an unchanged view are rendered once, then shown from memory.
          frame_view->use_view(view_hash(key), playing->cinemagraph->loop.frames);
          if (!frame_view->show_kept(ui.frame)) {
            cine::pose_frame(*playing->cinemagraph, ui.frame, posed);
            frame_view->render(posed, vp.camera, key.background);
            frame_view->keep(ui.frame);
            if (ui.playing) stats_render_ms += frame_view->last_render_ms(), ++stats_rendered;
          }
        } else {
          frame_view->render(*state.scene, vp.camera, key.background);
        }
        last_render = key;
        if (playing && first_frame_pending) {
          first_frame_pending = false;
          const auto t = submit_time.find(playing->change);
          if (args.stats && t != submit_time.end())
            std::printf("cinesplat: stats: change %llu -> first frame of its loop %.3f s (%s %.3f s, simulate %.3f s, "
                        "render %.0f ms)\n",
                        (unsigned long long)playing->change,
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - t->second).count(),
                        playing->rebuilt ? "build" : "update", playing->rebuilt ? playing->cinemagraph->build_s : 0.0,
                        playing->cinemagraph->simulate_s, frame_view->last_render_ms());
          submit_time.erase(submit_time.begin(), t);
        }
      }
    }

    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb_w, fb_h);
    const Eigen::Vector3f& bgc = state.doc.project.render.background;
    glClearColor(bgc.x() * 0.5f, bgc.y() * 0.5f, bgc.z() * 0.5f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    if (playing && ui.playing) stats_play_s += io.DeltaTime;

    // Autosave: every 60 s while there are changes not yet in the side file.
    const auto now = std::chrono::steady_clock::now();
    if (state.dirty() && state.change_count != autosaved_change && now - last_autosave > std::chrono::seconds(60)) {
      if (auto st = cine::ui::write_autosave(state); !st) state.message = {st.message(), true};
      last_autosave = now, autosaved_change = state.change_count;
    }

    // Screenshots: the script's, or --screenshot once the preview has its loop.
    ++frame_count;
    glFinish();
    if (script) {
      if (auto shot = script->pending_screenshot()) {
        if (auto st = save_back_buffer(shot->string(), fb_w, fb_h); !st) return error_exit(st.message());
        std::printf("cinesplat: %s: %dx%d\n", shot->string().c_str(), fb_w, fb_h);
        script->screenshot_taken();
      }
      if (!script->error().empty()) {
        std::fprintf(stderr, "cinesplat: error: %s\n", script->error().c_str());
        exit_code = script->exit_code();
        break;
      }
      if (script->finished() && !ui.confirm_quit) break;
      if (pstatus.busy) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } else if (!args.screenshot.empty()) {
      const bool settled = (!job || job_opened) &&
                           (!state.has_document() || (!pstatus.busy && (playing || !pstatus.error.empty())));
      if (!settled) {
        --frame_count;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      } else if (frame_count >= args.frames) {
        if (auto st = save_back_buffer(args.screenshot, fb_w, fb_h); !st) return error_exit(st.message());
        std::printf("cinesplat: %s: %dx%d after %d frames\n", args.screenshot.c_str(), fb_w, fb_h, frame_count);
        break;
      }
    }
    ctx.swap_buffers();
  }
  if (args.stats && stats_frames > 0)
    std::printf("cinesplat: stats: playback %.1f fps over %ld frames, %ld of them rendered (%.1f ms each at %dx%d), "
                "the others shown from memory\n",
                stats_play_s > 0 ? stats_frames / stats_play_s : 0.0, stats_frames, stats_rendered,
                stats_rendered ? stats_render_ms / stats_rendered : 0.0, frame_view->width(), frame_view->height());
  cine::ui::remove_autosave(state);  // only a crash leaves an autosave to recover
  preview.reset();
  export_job.reset();
  job.reset();  // cancels and waits; the scene so far is saved
  frame_view.reset();  // GL objects go before the context
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return exit_code;
}

#pragma once
// What the Export dialog edits besides the project (plain data; the camera lives in the project's
// export section, cine/project/project.h, so the CLI repeats it).
#include <string>

#include "cine/gpu/video_encoder.h"

namespace cine::ui {

struct ExportForm {
  bool filled = false;              // taken from the project's export section when the dialog first opens
  std::string path = "loop.mp4";    // the extension follows the format
  // The path is the project file's export/path (not typed or picked by the user): it must stay
  // inside the project's folder (cine/project/output_path.h), as `cinesplat-cli animate` requires.
  bool path_from_project = false;
  gpu::VideoFormat format = gpu::VideoFormat::mp4;
  int width = 900, height = 900;
  int frames = 48;                  // video frames; more than one loop repeats it
  int crf = 18;                     // H.264 / VP9 quality: lower is better
};

enum class ExportAsk { none, start, cancel };

}  // namespace cine::ui

#pragma once
// The Open-dataset panel: a dataset folder, training size and length (iterations, or a time
// budget as `reconstruct --time` has), the background it trains on (as `reconstruct --background`
// and `--random-background`), Start / Cancel, and the
// running reconstruction's progress. The panel edits the form and reports the button pressed; the
// editor owns the job (cine/recon/training_job.h) and shows its snapshots in the viewer.
#include <string>

#include "cine/recon/reconstruction.h"
#include "cine/recon/training_job.h"

namespace cine::ui {

// What the photos are trained on: the dataset's own colour (RGBA images are composited on it),
// the training photos' mean colour (`--background mean`, for opaque captures), or a colour.
enum class TrainingBackground { dataset, mean, colour };

struct ReconstructForm {
  std::string dataset;             // NeRF-synthetic folder / transforms*.json / COLMAP folder
  std::string output;              // empty: <dataset name>.ply in the working folder
  int downscale = 4;               // lego: 800 / 4 = 200 px
  int iterations = 3000;
  double time_minutes = 0;         // > 0: the schedule is fitted to this wall-clock budget instead
  int holdout = 8;
  TrainingBackground background = TrainingBackground::dataset;
  Eigen::Vector3f colour = Eigen::Vector3f::Ones();  // for TrainingBackground::colour, 0..1
  bool random_background = false;  // a random colour each step (`--random-background`)
  bool masks_to_background = false;  // masked pixels trained to the background, not left out (`--masks`)
  bool skip_missing = false;       // train without listed images that are missing (`--skip-missing`)
};

// The PLY a form writes: its output, or <dataset name>.ply when that is empty.
std::string output_path(const ReconstructForm& form);
// The options a form asks for; an error names the field when it is unusable.
Result<recon::ReconstructOptions> reconstruct_options(const ReconstructForm& form);

enum class ReconstructAction { none, start, cancel };
// `progress` is the current job's, or null when none has run; `open`, when given, gets the
// window's close button.
ReconstructAction reconstruct_panel(ReconstructForm& form, const recon::TrainingProgress* progress,
                                    const std::string& form_error, bool* open = nullptr);

}  // namespace cine::ui

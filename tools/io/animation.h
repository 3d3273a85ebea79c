#pragma once
// The report's animation of the crane's motion (docs/architecture.md): inline SVG and a few lines
// of script, no network, with play/pause and a time slider; runs side by side on one clock (the
// initial and the optimal drive). The kind draws itself (crane::CraneDefinition::Sketch); the
// boom's elastic deflection is magnified so that it shows.

#include <string>
#include <vector>

#include "crane/crane_definition.h"
#include "crane/trajectory.h"

namespace rfekit::io {

struct AnimatedRun {
  std::string title;                            // "initial drive (modal-3)"
  const crane::Trajectory* trajectory = nullptr;  // recorded, of a model of the crane
};

struct Animation {
  std::string html;    // the SVG panels, the controls and the script; empty: nothing to draw
  int frames = 0;      // frames per run
  double magnify = 1;  // the deflection's magnification
};

// At most `max_frames` frames per run, evenly spaced in time over the first run's trajectory.
Animation AnimateRuns(const crane::CraneDefinition& crane, const std::vector<AnimatedRun>& runs,
                      int max_frames = 240);

}  // namespace rfekit::io

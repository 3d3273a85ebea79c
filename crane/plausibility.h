#pragma once
// Plausibility of a crane's parameters (docs/model-files.md, "Plausibility warnings"): values that
// are valid but far outside what cranes have — usually a unit mistake (EI in kN m^2, a load in
// tonnes, an angle in radians where the file takes degrees). Each kind lists its own
// (CraneDefinition::Plausibility); the command line prints them as warnings at the key's line
// before any work, and `--strict` makes them errors.

#include <string>
#include <vector>

#include "rfe/beam.h"

namespace rfekit::crane {

struct PlausibilityNote {
  std::string key;       // the model-file key to look at ("load.mass", "boom.section[0].EI")
  std::string quantity;  // what is judged ("the first clamped bending frequency of the boom")
  double value = 0.0;    // its value, in `unit`
  std::string unit;      // "Hz", "kg", "-" (dimensionless)
  double low = 0.0;      // the usual range [low, high]
  double high = 0.0;
  std::string hint;      // the likely mistake ("is EI in kN m^2? the file takes N m^2")

  // "the load's mass is 15 kg, outside the usual 100 ... 1e+06 kg (is it in tonnes? ...)".
  std::string Message() const;
};

// A note when `value` lies outside [low, high] (none otherwise).
void NoteIfOutside(std::vector<PlausibilityNote>* notes, std::string key, std::string quantity,
                   double value, std::string unit, double low, double high, std::string hint);

// The boom's own: its first clamped bending frequency (0.2 ... 50 Hz) and its static tip
// deflection under its own weight, held horizontal, per unit length (1e-5 ... 0.05).
// Quantities the division cannot give (a boom it refuses) are left out.
std::vector<PlausibilityNote> BoomPlausibility(const rfe::BeamSpec& boom, double gravity);

// The static stretch m g / EA of a rope holding a load of `mass` (usual 1e-5 ... 0.02) and the
// load mass itself (usual 50 kg ... 1e6 kg), at the given keys; the stretch is not judged when
// the mass already is.
void RopeAndLoadPlausibility(std::vector<PlausibilityNote>* notes, double mass, double gravity,
                             double EA, const std::string& mass_key, const std::string& ea_key);

}  // namespace rfekit::crane

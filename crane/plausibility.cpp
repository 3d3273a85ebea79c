#include "crane/plausibility.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <Eigen/Dense>

#include "crane/parameter_table.h"
#include "rfe/rfe_model.h"

namespace rfekit::crane {
namespace {

std::string WithUnit(double value, const std::string& unit) {
  const std::string v = FormatNumber(value, 3);
  return unit == "-" || unit.empty() ? v : v + " " + unit;
}

}  // namespace

std::string PlausibilityNote::Message() const {
  std::string m = quantity + " is " + WithUnit(value, unit) + ", outside the usual " +
                  FormatNumber(low, 3) + " ... " + WithUnit(high, unit);
  if (!hint.empty()) m += " (" + hint + ")";
  return m;
}

void NoteIfOutside(std::vector<PlausibilityNote>* notes, std::string key, std::string quantity,
                   double value, std::string unit, double low, double high, std::string hint) {
  if (!std::isfinite(value) || (value >= low && value <= high)) return;
  notes->push_back({std::move(key), std::move(quantity), value, std::move(unit), low, high,
                    std::move(hint)});
}

std::vector<PlausibilityNote> BoomPlausibility(const rfe::BeamSpec& boom, double gravity) {
  std::vector<PlausibilityNote> notes;
  std::optional<rfe::RfeModel> built;
  try {
    built.emplace(rfe::RfeModel::Build(boom));
  } catch (const std::invalid_argument&) {
    return notes;  // the loader reports what the division refuses
  }
  const rfe::RfeModel& model = *built;
  const std::string ei_key = "boom.section[0].EI";
  const double f1 = model.FirstClampedFrequency() / (2.0 * std::numbers::pi);
  NoteIfOutside(&notes, ei_key, "the boom's first clamped bending frequency", f1, "Hz", 0.2, 50.0,
                f1 < 0.2 ? "is EI in kN m^2? the file takes N m^2; or mass_per_length in g/m?"
                         : "is EI too large, or mass_per_length in t/m? the file takes kg/m");
  // Static deflection of the chain held horizontal under gravity: K q = g D1 (small rotations),
  // tip deflection t(L) . q.
  const Eigen::VectorXd c = model.StiffnessMatrix().diagonal();
  const Eigen::VectorXd q = (gravity * model.GravityCoupling()).cwiseQuotient(c);
  const double deflection = model.TransverseInfluence(model.Length()).dot(q);
  NoteIfOutside(&notes, ei_key,
                "the boom's static tip deflection under its own weight, held horizontal, per unit "
                "length",
                deflection / model.Length(), "-", 1e-5, 0.05,
                deflection / model.Length() > 0.05
                    ? "is EI in kN m^2? the file takes N m^2"
                    : "is EI too large, or mass_per_length too small (kg/m)?");
  return notes;
}

void RopeAndLoadPlausibility(std::vector<PlausibilityNote>* notes, double mass, double gravity,
                             double EA, const std::string& mass_key, const std::string& ea_key) {
  const std::size_t before = notes->size();
  NoteIfOutside(notes, mass_key, "the load's mass", mass, "kg", 50.0, 1e6,
                mass < 50.0 ? "is it in tonnes? the file takes kg" : "is it in grams? the file takes kg");
  if (notes->size() != before) return;  // the stretch follows from the mass: one note is enough
  NoteIfOutside(notes, ea_key, "the rope's static stretch m g / EA under the load", mass * gravity / EA,
                "-", 1e-5, 0.02,
                mass * gravity / EA > 0.02 ? "is EA in kN? the file takes N"
                                           : "is EA too large for a rope (N)?");
}

}  // namespace rfekit::crane

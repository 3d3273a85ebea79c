#include "tools/model_file.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "tools/input_error.h"

namespace rfekit::tools {
namespace {

// ---------------------------------------------------------------------------------------------
// Known keys of every table (docs/model-files.md lists them with units, defaults and ranges).

const std::vector<std::string> kRootKeys = {"boom", "crane", "luffing_rope", "winch",
                                            "hoist_rope", "load", "deck", "lift",
                                            "drive", "integration"};
const std::vector<std::string> kBoomKeys = {"elements", "damping_ratio", "sde_damping_time",
                                            "section", "point_mass"};
const std::vector<std::string> kSectionKeys = {"length", "EI", "EI_lateral", "GJ",
                                               "EA", "mass_per_length", "elements"};
const std::vector<std::string> kPointMassKeys = {"position", "mass", "inertia"};
const std::vector<std::string> kCraneKeys = {"name", "gravity", "phi0"};
const std::vector<std::string> kLuffingKeys = {"anchor", "stiffness", "damping"};
const std::vector<std::string> kWinchKeys = {"drum", "radius", "inertia", "viscous_damping"};
const std::vector<std::string> kHoistKeys = {"EA", "damping_time"};
const std::vector<std::string> kLoadKeys = {"mass"};
const std::vector<std::string> kDeckKeys = {
    "mean_level",        "heave_amplitude", "heave_frequency",      "heave_phase",
    "contact_stiffness", "contact_damping", "friction_coefficient", "friction_velocity"};
const std::vector<std::string> kLiftKeys = {"t_A", "t_R", "t_H", "t_B", "n1",
                                            "n2", "y_min", "rope_speed_tolerance",
                                            "no_recontact"};
const std::vector<std::string> kDriveKeys = {"torque", "acceleration"};
const std::vector<std::string> kTorqueKeys = {"initial", "min", "max", "interpolation"};
const std::vector<std::string> kAccelerationKeys = {"rope_speed", "initial", "min", "max",
                                                    "interpolation"};
const std::vector<std::string> kIntegrationKeys = {"dt", "output_dt"};
const std::vector<std::string> kInterpolationNames = {"linear", "spline"};

// Physical-consistency thresholds at phi0 (rigid geometry).
// Luffing-rope moment arm about the foot pin below 1 % of L counts as "on the boom line": the
// rope tension needed to hold the boom would be > 100x the boom weight moment / L.
constexpr double kMinLuffingArmRatio = 0.01;
// Drum closer to the tip than 0.1 % of L counts as coinciding (the rope direction e_1 of
// MODELS.md 4.2 is then undefined).
constexpr double kMinDrumTipDistanceRatio = 1e-3;

constexpr double kDegree = std::numbers::pi / 180.0;  // rad per degree

// Upper bounds of the counts that size the model. Elements: the CLI's --elements range (a full
// RFE model of 1e5 sdes already needs minutes per lift; 2e9 made `rfekit modes` hang). Lift
// sub-intervals: n1 + n2 + 1 decision values must not overflow an int (n1 = 2^31 - 1 did).
constexpr int kMaxElements = 100000;
constexpr int kMaxSubintervals = 10000;

double DegreesToRadians(double degrees) {
  // Same operation order as the struct defaults (60.0 * pi / 180.0), so 60 and 90 degrees give
  // bit-identical radians.
  return degrees * std::numbers::pi / 180.0;
}

using Position = toml::source_position;

// Messages are one line (tools/input_error.h): control characters quoted from the file (a key
// "a\nb", a string value, toml++ describing the character it saw) are written as escapes.
// Found by the model-file fuzzer (tests/fuzz/regressions/model_file/).
std::string Printable(std::string text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += ch;
    }
  }
  return out;
}

// Derived quantities (tip height, moment arm, ...) in messages: 6 significant digits.
std::string Short(double value) { return FormatNumber(value, 6); }

// ---------------------------------------------------------------------------------------------
// What a valid number is: optional lower/upper bounds, open or closed, a unit, and a note.

struct Rule {
  enum class Bound { kNone, kOpen, kClosed };
  Bound lower = Bound::kNone;
  double lo = 0.0;
  Bound upper = Bound::kNone;
  double hi = 0.0;
  std::string unit;  // "-" for dimensionless
  std::string note;  // appended to the expectation, e.g. "(the boom length)"

  bool Accepts(double v) const {
    if (!std::isfinite(v)) return false;
    if (lower == Bound::kOpen && !(v > lo)) return false;
    if (lower == Bound::kClosed && !(v >= lo)) return false;
    if (upper == Bound::kOpen && !(v < hi)) return false;
    if (upper == Bound::kClosed && !(v <= hi)) return false;
    return true;
  }

  std::string Expected() const {
    std::string s;
    if (lower == Bound::kNone && upper == Bound::kNone) {
      s = "a finite number";
    } else if (upper == Bound::kNone) {
      if (lo == 0.0) {
        s = lower == Bound::kOpen ? "a positive number" : "a number >= 0";
      } else {
        s = std::string("a number ") + (lower == Bound::kOpen ? "> " : ">= ") + FormatNumber(lo);
      }
    } else if (lower == Bound::kNone) {
      s = std::string("a number ") + (upper == Bound::kOpen ? "< " : "<= ") + FormatNumber(hi);
    } else {
      s = std::string("a number in ") + (lower == Bound::kOpen ? "(" : "[") + FormatNumber(lo) +
          ", " + FormatNumber(hi) + (upper == Bound::kOpen ? ")" : "]");
    }
    s += unit == "-" ? " (dimensionless)" : " (" + unit + ")";
    if (!note.empty()) s += " " + note;
    return s;
  }
};

Rule AnyNumber(std::string unit) {
  Rule r;
  r.unit = std::move(unit);
  return r;
}
Rule Between(Rule::Bound lower, double lo, double hi, Rule::Bound upper, std::string unit,
             std::string note = {}) {
  Rule r;
  r.lower = lower;
  r.lo = lo;
  r.upper = upper;
  r.hi = hi;
  r.unit = std::move(unit);
  r.note = std::move(note);
  return r;
}
Rule AtLeast(double lo, Rule::Bound lower, std::string unit, std::string note = {}) {
  return Between(lower, lo, 0.0, Rule::Bound::kNone, std::move(unit), std::move(note));
}
Rule Positive(std::string unit) { return AtLeast(0.0, Rule::Bound::kOpen, std::move(unit)); }
Rule NonNegative(std::string unit) { return AtLeast(0.0, Rule::Bound::kClosed, std::move(unit)); }

// What a node holds, for "found ...".
std::string Describe(const toml::node& node) {
  if (const auto* v = node.as_integer()) return std::to_string(v->get()) + " (an integer)";
  if (const auto* v = node.as_floating_point()) {
    const double x = v->get();
    if (!std::isfinite(x)) return FormatNumber(x) + " (not a finite number)";
    return FormatFloatLiteral(x);
  }
  if (const auto* v = node.as_string()) return "\"" + v->get() + "\" (a string)";
  if (const auto* v = node.as_boolean()) {
    return std::string(v->get() ? "true" : "false") + " (a boolean)";
  }
  if (node.is_array_of_tables()) return "an array of tables";
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  return "a date/time";
}

// ---------------------------------------------------------------------------------------------
// Context of one file: its name, and where each key path was found (for cross-field checks).

class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(Position p, std::string key, std::string expected, std::string found,
                         std::string hint = {}) const {
    throw InputError(source_, static_cast<int>(p.line), static_cast<int>(p.column),
                     Printable(std::move(key)), Printable(std::move(expected)),
                     Printable(std::move(found)), Printable(std::move(hint)));
  }

  void Record(const std::string& path, Position p, bool present) {
    where_[path] = Entry{p, present};
  }
  // Where a key path was read (its value, or its table when absent); 1:1 when never read.
  Position Where(const std::string& path) const {
    const auto it = where_.find(path);
    if (it == where_.end()) return Position{1, 1};
    return it->second.position;
  }
  bool Present(const std::string& path) const {
    const auto it = where_.find(path);
    return it != where_.end() && it->second.present;
  }

 private:
  struct Entry {
    Position position;
    bool present = false;
  };
  std::string source_;
  std::map<std::string, Entry> where_;
};

Position Valid(Position p) { return p.line == 0 ? Position{1, 1} : p; }

// A view of one table (possibly absent: then every read gives its default). Unknown keys are
// rejected on construction, so a misspelt key is reported (with a hint) before the "missing
// required key" it causes.
class TableView {
 public:
  // `display` names the table in messages ("[boom]", "[[boom.section]]"); empty: "[path]".
  TableView(Context& context, const toml::table* table, std::string path, Position position,
            const std::vector<std::string>& known, std::string display = {})
      : context_(context),
        table_(table),
        path_(std::move(path)),
        display_(display.empty() ? "[" + path_ + "]" : std::move(display)),
        position_(Valid(table != nullptr ? table->source().begin : position)) {
    if (table_ == nullptr) return;
    for (auto&& [key, node] : *table_) {
      const std::string name(key.str());
      bool is_known = false;
      for (const auto& k : known) is_known = is_known || k == name;
      if (!is_known) {
        context_.Fail(Valid(key.source().begin), Path(name),
                      path_.empty() ? "a known top-level table" : "a known key of " + display_,
                      "an unknown key", NearestNameHint(name, known));
      }
    }
  }

  const std::string& path() const { return path_; }
  Position position() const { return position_; }
  bool present() const { return table_ != nullptr; }
  std::string Path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  bool Has(std::string_view key) const {
    return table_ != nullptr && table_->get(key) != nullptr;
  }

  // The node of a key (null when absent); records where it is for cross-field checks.
  const toml::node* Node(std::string_view key) const {
    const toml::node* node = table_ != nullptr ? table_->get(key) : nullptr;
    context_.Record(Path(key), node != nullptr ? Valid(node->source().begin) : position_,
                    node != nullptr);
    return node;
  }

  // Fails at the value of `key` (or at the table when the key is absent).
  [[noreturn]] void FailAt(std::string_view key, std::string expected, std::string found,
                           std::string hint = {}) const {
    const toml::node* node = table_ != nullptr ? table_->get(key) : nullptr;
    context_.Fail(node != nullptr ? Valid(node->source().begin) : position_, Path(key),
                  std::move(expected), std::move(found), std::move(hint));
  }

  [[noreturn]] void FailMissing(std::string_view key, const std::string& expected) const {
    context_.Fail(position_, Path(key), expected,
                  "nothing: the key is required in " + display_);
  }

  std::optional<double> OptionalReal(std::string_view key, const Rule& rule) const {
    const toml::node* node = Node(key);
    if (node == nullptr) return std::nullopt;
    return RealOf(*node, Path(key), rule);
  }
  double Real(std::string_view key, double fallback, const Rule& rule) const {
    return OptionalReal(key, rule).value_or(fallback);
  }
  double RequiredReal(std::string_view key, const Rule& rule) const {
    const auto v = OptionalReal(key, rule);
    if (!v) FailMissing(key, rule.Expected());
    return *v;
  }

  // `max` bounds counts that size the model (elements, sub-intervals): a value above it would
  // overflow sums or make the run hang instead of failing (issue 7, found by review/fuzzing).
  std::optional<int> OptionalInteger(std::string_view key, int min, std::string_view what,
                                     int max = std::numeric_limits<int>::max()) const {
    const toml::node* node = Node(key);
    if (node == nullptr) return std::nullopt;
    const std::string expected = "an integer >= " + std::to_string(min) + " (" +
                                 std::string(what) + ")";
    if (const auto* f = node->as_floating_point()) {
      const double x = f->get();
      std::string hint;
      if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 1e15) {
        hint = "write " + std::to_string(static_cast<std::int64_t>(x)) +
               " without a decimal point";
      }
      context_.Fail(Valid(node->source().begin), Path(key), expected,
                    Describe(*node) + " (a floating-point number)", hint);
    }
    const auto* i = node->as_integer();
    if (i == nullptr) context_.Fail(Valid(node->source().begin), Path(key), expected, Describe(*node));
    const std::int64_t v = i->get();
    if (v < min) context_.Fail(Valid(node->source().begin), Path(key), expected, std::to_string(v));
    if (v > max) {
      context_.Fail(Valid(node->source().begin), Path(key),
                    "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "] (" +
                        std::string(what) + ")",
                    std::to_string(v));
    }
    return static_cast<int>(v);
  }
  int Integer(std::string_view key, int fallback, int min, std::string_view what,
              int max = std::numeric_limits<int>::max()) const {
    return OptionalInteger(key, min, what, max).value_or(fallback);
  }

  bool Boolean(std::string_view key, bool fallback) const {
    const toml::node* node = Node(key);
    if (node == nullptr) return fallback;
    const auto* b = node->as_boolean();
    if (b == nullptr) {
      context_.Fail(Valid(node->source().begin), Path(key), "a boolean (true or false)",
                    Describe(*node));
    }
    return b->get();
  }

  std::string String(std::string_view key, const std::string& fallback) const {
    const toml::node* node = Node(key);
    if (node == nullptr) return fallback;
    const auto* s = node->as_string();
    if (s == nullptr || s->get().empty()) {
      context_.Fail(Valid(node->source().begin), Path(key), "a non-empty string",
                    s == nullptr ? Describe(*node) : "an empty string");
    }
    return s->get();
  }

  // A string out of a fixed set of names; returns its index, or `fallback` when absent.
  int Choice(std::string_view key, int fallback, const std::vector<std::string>& names) const {
    const toml::node* node = Node(key);
    if (node == nullptr) return fallback;
    std::string expected = "one of";
    for (std::size_t i = 0; i < names.size(); ++i) {
      expected += (i == 0 ? " \"" : ", \"") + names[i] + "\"";
    }
    const auto* s = node->as_string();
    if (s == nullptr) context_.Fail(Valid(node->source().begin), Path(key), expected, Describe(*node));
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (s->get() == names[i]) return static_cast<int>(i);
    }
    context_.Fail(Valid(node->source().begin), Path(key), expected, Describe(*node),
                  NearestNameHint(s->get(), names, "values"));
  }

  // A point [x, y].
  Eigen::Vector2d Point(std::string_view key, const Eigen::Vector2d& fallback,
                        const std::string& unit) const {
    const toml::node* node = Node(key);
    if (node == nullptr) return fallback;
    const std::string expected = "a point [x, y] of two finite numbers (" + unit + ")";
    const auto* a = node->as_array();
    if (a == nullptr) context_.Fail(Valid(node->source().begin), Path(key), expected, Describe(*node));
    if (a->size() != 2) {
      context_.Fail(Valid(node->source().begin), Path(key), expected,
                    "an array of " + std::to_string(a->size()) +
                        (a->size() == 1 ? " value" : " values"));
    }
    const Rule rule = AnyNumber(unit);
    Eigen::Vector2d p;
    for (int i = 0; i < 2; ++i) {
      p[i] = RealOf(*a->get(static_cast<std::size_t>(i)),
                    Path(key) + "[" + std::to_string(i) + "]", rule);
    }
    return p;
  }

  // A list of numbers, each checked against `rule`.
  std::vector<double> RealList(std::string_view key, const std::vector<double>& fallback,
                               const Rule& rule) const {
    const toml::node* node = Node(key);
    if (node == nullptr) return fallback;
    const auto* a = node->as_array();
    if (a == nullptr) {
      context_.Fail(Valid(node->source().begin), Path(key), "an array of numbers (" + rule.unit + ")",
                    Describe(*node));
    }
    std::vector<double> values;
    values.reserve(a->size());
    for (std::size_t i = 0; i < a->size(); ++i) {
      values.push_back(RealOf(*a->get(i), Path(key) + "[" + std::to_string(i) + "]", rule));
    }
    return values;
  }

  // A sub-table [path.key] (absent -> an absent view).
  TableView Subtable(std::string_view key, const std::vector<std::string>& known) const {
    const toml::node* node = Node(key);
    if (node != nullptr && !node->is_table()) {
      context_.Fail(Valid(node->source().begin), Path(key), "a table [" + Path(key) + "]",
                    Describe(*node));
    }
    return TableView(context_, node != nullptr ? node->as_table() : nullptr, Path(key),
                     position_, known);
  }

  // An array of tables [[path.key]]; null when absent.
  const toml::array* TableArray(std::string_view key) const {
    const toml::node* node = Node(key);
    if (node == nullptr) return nullptr;
    const auto* a = node->as_array();
    if (a == nullptr || (!a->empty() && !a->is_array_of_tables())) {
      context_.Fail(Valid(node->source().begin), Path(key),
                    "an array of tables [[" + Path(key) + "]]", Describe(*node),
                    node->is_table() ? "write [[" + Path(key) + "]] with double brackets" : "");
    }
    return a;
  }

  // Element `index` of an array of tables, as a view.
  TableView Element(const toml::array& array, std::string_view key, std::size_t index,
                    const std::vector<std::string>& known) const {
    const toml::table* t = array.get(index)->as_table();
    return TableView(context_, t, Path(key) + "[" + std::to_string(index) + "]",
                     Valid(t->source().begin), known, "[[" + Path(key) + "]]");
  }

 private:
  double RealOf(const toml::node& node, const std::string& path, const Rule& rule) const {
    double v = 0.0;
    if (const auto* i = node.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = node.as_floating_point()) {
      v = f->get();
    } else {
      context_.Fail(Valid(node.source().begin), path, rule.Expected(), Describe(node),
                    node.is_string() ? "write the number without quotes" : "");
    }
    if (!rule.Accepts(v)) {
      context_.Fail(Valid(node.source().begin), path, rule.Expected(),
                    node.is_integer() ? std::to_string(node.as_integer()->get()) : Describe(node));
    }
    return v;
  }

  Context& context_;
  const toml::table* table_;
  std::string path_;
  std::string display_;
  Position position_;
};

// ---------------------------------------------------------------------------------------------

toml::table Parse(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError::Syntax(source, static_cast<int>(b.line), static_cast<int>(b.column),
                             "invalid TOML: " + Printable(std::string(e.description())));
  }
}

// Fails at the first of `paths` given in the file (else at where the first one would be), naming
// that key: for checks that involve several keys, the one the user wrote is the one to fix.
[[noreturn]] void FailAtFirstPresent(const Context& context,
                                     const std::vector<std::string>& paths, std::string expected,
                                     std::string found, std::string hint = {}) {
  for (const auto& p : paths) {
    if (context.Present(p)) {
      context.Fail(context.Where(p), p, std::move(expected), std::move(found), std::move(hint));
    }
  }
  context.Fail(context.Where(paths.front()), paths.front(), std::move(expected), std::move(found),
               std::move(hint));
}

rfe::BeamSpec ReadBoom(const TableView& boom) {
  rfe::BeamSpec spec;  // BeamSpec defaults for what the file leaves out
  spec.damping_ratio = boom.OptionalReal(
      "damping_ratio", Between(Rule::Bound::kClosed, 0.0, 1.0, Rule::Bound::kOpen, "-",
                               "(zeta of the first clamped bending mode)"));
  spec.sde_damping_time = boom.OptionalReal("sde_damping_time", NonNegative("s"));
  if (spec.damping_ratio && spec.sde_damping_time) {
    boom.FailAt("sde_damping_time", "at most one of damping_ratio and sde_damping_time",
                "both", "keep damping_ratio (modal damping of the first mode) or "
                        "sde_damping_time (beta of d_k = beta c_k), not both");
  }

  const toml::array* sections = boom.TableArray("section");
  if (sections == nullptr || sections->empty()) {
    boom.FailMissing("section", "at least one [[boom.section]] table with length (m), EI "
                                "(N m^2) and mass_per_length (kg/m)");
  }
  for (std::size_t i = 0; i < sections->size(); ++i) {
    const TableView s = boom.Element(*sections, "section", i, kSectionKeys);
    rfe::BeamSection section;
    section.length = s.RequiredReal("length", Positive("m"));
    section.EI = s.RequiredReal("EI", Positive("N m^2"));
    section.EI_lateral = s.OptionalReal("EI_lateral", Positive("N m^2"));
    section.GJ = s.OptionalReal("GJ", Positive("N m^2"));
    section.EA = s.OptionalReal("EA", Positive("N"));
    section.mass_per_length = s.RequiredReal("mass_per_length", NonNegative("kg/m"));
    section.elements = s.Integer("elements", 0, 1, "segments of this section", kMaxElements);
    spec.sections.push_back(section);
  }
  {
    std::int64_t explicit_total = 0;  // at most size * kMaxElements: no overflow in 64 bits
    for (const auto& section : spec.sections) explicit_total += section.elements;
    if (explicit_total > kMaxElements) {
      const std::size_t last = spec.sections.size() - 1;
      boom.Element(*sections, "section", last, kSectionKeys)
          .FailAt("elements",
                  "segments of all sections summing to at most " + std::to_string(kMaxElements),
                  "a sum of " + std::to_string(explicit_total));
    }
  }

  const int n_sections = static_cast<int>(spec.sections.size());
  spec.elements =
      boom.Integer("elements", spec.elements, 1, "segments over the whole boom", kMaxElements);
  if (spec.elements < n_sections) {
    boom.FailAt("elements",
                "an integer >= the number of sections, " + std::to_string(n_sections) +
                    " (at least one segment per section)",
                std::to_string(spec.elements));
  }

  const double length = spec.Length();
  if (const toml::array* masses = boom.TableArray("point_mass")) {
    for (std::size_t i = 0; i < masses->size(); ++i) {
      const TableView m = boom.Element(*masses, "point_mass", i, kPointMassKeys);
      rfe::PointMass pm;
      pm.position = m.RequiredReal(
          "position", Between(Rule::Bound::kClosed, 0.0, length, Rule::Bound::kClosed, "m",
                              "(from the foot; the boom is " + FormatNumber(length) + " m long)"));
      pm.mass = m.RequiredReal("mass", NonNegative("kg"));
      pm.inertia = m.Real("inertia", pm.inertia, NonNegative("kg m^2"));
      spec.point_masses.push_back(pm);
    }
  }
  return spec;
}

crane::DriveInterpolation ReadInterpolation(const TableView& t,
                                            crane::DriveInterpolation fallback) {
  const int index = t.Choice("interpolation",
                             fallback == crane::DriveInterpolation::kPiecewiseLinear ? 0 : 1,
                             kInterpolationNames);
  return index == 0 ? crane::DriveInterpolation::kPiecewiseLinear
                    : crane::DriveInterpolation::kCubicSpline;
}

// min < max, the initial list has n1 + n2 + 1 values, each within [min, max].
void CheckDriveNodes(const Context& context, const TableView& t, const std::vector<double>& initial,
                     double min, double max, int n_nodes, const std::string& unit,
                     bool initial_required) {
  if (!(min < max)) {
    FailAtFirstPresent(context, {t.Path("max"), t.Path("min")},
                       "max > min (" + unit + ")",
                       "min = " + FormatNumber(min) + ", max = " + FormatNumber(max));
  }
  if (initial.empty() && !initial_required && !t.Has("initial")) return;
  if (static_cast<int>(initial.size()) != n_nodes) {
    const std::string expected = "n1 + n2 + 1 = " + std::to_string(n_nodes) +
                                 " nodal values (" + unit + ")";
    const std::string found =
        std::to_string(initial.size()) + (initial.size() == 1 ? " value" : " values");
    if (t.Has("initial")) {
      t.FailAt("initial", expected, found,
               "the lift has n1 start-up and n2 braking sub-intervals ([lift] n1, n2)");
    }
    FailAtFirstPresent(context, {"lift.n1", "lift.n2"}, expected + " in " + t.Path("initial"),
                       "the default list of " + found,
                       "give [" + t.path() + "] initial with " + std::to_string(n_nodes) +
                           " values");
  }
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (initial[i] < min || initial[i] > max) {
      const std::string path = t.Path("initial") + "[" + std::to_string(i) + "]";
      const toml::node* list = t.Node("initial");
      Position p = t.position();
      if (list != nullptr && list->as_array() != nullptr) {
        p = Valid(list->as_array()->get(i)->source().begin);
      }
      context.Fail(p, path,
                   "a value in [min, max] = [" + FormatNumber(min) + ", " + FormatNumber(max) +
                       "] (" + unit + ")",
                   FormatNumber(initial[i]));
    }
  }
}

crane::OnshoreCraneParams ReadOnshore(Context& context, const toml::table& root) {
  crane::OnshoreCraneParams p;
  const TableView top(context, &root, "", Position{1, 1}, kRootKeys);

  const TableView boom = top.Subtable("boom", kBoomKeys);
  if (boom.present()) p.boom = ReadBoom(boom);

  const TableView crane_table = top.Subtable("crane", kCraneKeys);
  p.name = crane_table.String("name", p.name);
  p.gravity = crane_table.Real("gravity", p.gravity, Positive("m/s^2"));
  if (const auto phi0 = crane_table.OptionalReal(
          "phi0", Between(Rule::Bound::kOpen, 0.0, 90.0, Rule::Bound::kOpen, "degrees",
                          "(luffing angle above the horizontal)"))) {
    p.phi0 = DegreesToRadians(*phi0);
  }

  const TableView luffing = top.Subtable("luffing_rope", kLuffingKeys);
  p.luffing.anchor = luffing.Point("anchor", p.luffing.anchor, "m");
  p.luffing.stiffness = luffing.Real("stiffness", p.luffing.stiffness, Positive("N/m"));
  p.luffing.damping = luffing.Real("damping", p.luffing.damping, NonNegative("N s/m"));

  const TableView winch = top.Subtable("winch", kWinchKeys);
  p.winch.drum = winch.Point("drum", p.winch.drum, "m");
  p.winch.radius = winch.Real("radius", p.winch.radius, Positive("m"));
  p.winch.inertia = winch.Real("inertia", p.winch.inertia, Positive("kg m^2"));
  p.winch.viscous_damping =
      winch.Real("viscous_damping", p.winch.viscous_damping, NonNegative("N m s"));

  const TableView rope = top.Subtable("hoist_rope", kHoistKeys);
  p.rope.EA = rope.Real("EA", p.rope.EA, Positive("N"));
  p.rope.damping_time = rope.Real("damping_time", p.rope.damping_time, NonNegative("s"));

  const TableView load = top.Subtable("load", kLoadKeys);
  p.load.mass = load.Real("mass", p.load.mass, Positive("kg"));

  const TableView deck = top.Subtable("deck", kDeckKeys);
  p.deck.mean_level = deck.Real("mean_level", p.deck.mean_level, AnyNumber("m"));
  p.deck.heave_amplitude =
      deck.Real("heave_amplitude", p.deck.heave_amplitude, NonNegative("m"));
  p.deck.heave_frequency =
      deck.Real("heave_frequency", p.deck.heave_frequency, NonNegative("rad/s"));
  if (const auto phase = deck.OptionalReal("heave_phase", AnyNumber("degrees"))) {
    p.deck.heave_phase = DegreesToRadians(*phase);
  }
  p.deck.contact_stiffness =
      deck.Real("contact_stiffness", p.deck.contact_stiffness, Positive("N/m"));
  p.deck.contact_damping =
      deck.Real("contact_damping", p.deck.contact_damping, NonNegative("N s/m"));
  p.deck.friction_coefficient =
      deck.Real("friction_coefficient", p.deck.friction_coefficient, NonNegative("-"));
  p.deck.friction_velocity =
      deck.Real("friction_velocity", p.deck.friction_velocity, Positive("m/s"));

  const TableView lift = top.Subtable("lift", kLiftKeys);
  p.lift.t_A = lift.Real("t_A", p.lift.t_A, AnyNumber("s"));
  p.lift.t_R = lift.Real("t_R", p.lift.t_R, AnyNumber("s"));
  p.lift.t_H = lift.Real("t_H", p.lift.t_H, AnyNumber("s"));
  p.lift.t_B = lift.Real("t_B", p.lift.t_B, AnyNumber("s"));
  {
    const std::vector<std::pair<std::string, double>> times = {
        {"t_A", p.lift.t_A}, {"t_R", p.lift.t_R}, {"t_H", p.lift.t_H}, {"t_B", p.lift.t_B}};
    for (std::size_t i = 0; i + 1 < times.size(); ++i) {
      const auto& [a, ta] = times[i];
      const auto& [b, tb] = times[i + 1];
      if (!(ta < tb)) {
        FailAtFirstPresent(context, {"lift." + b, "lift." + a},
                           "phase times t_A < t_R < t_H < t_B (s)",
                           a + " = " + FormatNumber(ta) + " s, " + b + " = " + FormatNumber(tb) +
                               " s");
      }
    }
  }
  p.lift.n1 = lift.Integer("n1", p.lift.n1, 1, "start-up sub-intervals", kMaxSubintervals);
  p.lift.n2 = lift.Integer("n2", p.lift.n2, 1, "braking sub-intervals", kMaxSubintervals);
  p.lift.y_min = lift.Real("y_min", p.lift.y_min, AnyNumber("m"));
  p.lift.rope_speed_tolerance =
      lift.Real("rope_speed_tolerance", p.lift.rope_speed_tolerance, Positive("m/s"));
  p.lift.no_recontact = lift.Boolean("no_recontact", p.lift.no_recontact);
  const int n_nodes = p.lift.n1 + p.lift.n2 + 1;

  const TableView drive = top.Subtable("drive", kDriveKeys);
  const TableView torque = drive.Subtable("torque", kTorqueKeys);
  const std::string torque_unit = "units of m_N g r_b";
  p.torque_drive.initial =
      torque.RealList("initial", p.torque_drive.initial, AnyNumber(torque_unit));
  p.torque_drive.min = torque.Real("min", p.torque_drive.min, AnyNumber(torque_unit));
  p.torque_drive.max = torque.Real("max", p.torque_drive.max, AnyNumber(torque_unit));
  p.torque_drive.interpolation = ReadInterpolation(torque, p.torque_drive.interpolation);
  CheckDriveNodes(context, torque, p.torque_drive.initial, p.torque_drive.min, p.torque_drive.max,
                  n_nodes, torque_unit, /*initial_required=*/true);

  const TableView acceleration = drive.Subtable("acceleration", kAccelerationKeys);
  auto& ad = p.acceleration_drive;
  ad.rope_speed = acceleration.Real("rope_speed", ad.rope_speed, Positive("m/s"));
  ad.initial = acceleration.RealList("initial", ad.initial, AnyNumber("rad/s^2"));
  ad.min = acceleration.Real("min", ad.min, AnyNumber("rad/s^2"));
  ad.max = acceleration.Real("max", ad.max, AnyNumber("rad/s^2"));
  ad.interpolation = ReadInterpolation(acceleration, ad.interpolation);
  CheckDriveNodes(context, acceleration, ad.initial, ad.min, ad.max, n_nodes, "rad/s^2",
                  /*initial_required=*/false);

  const TableView integration = top.Subtable("integration", kIntegrationKeys);
  const double lift_duration = p.lift.t_B - p.lift.t_A;
  p.integration.dt = integration.Real(
      "dt", p.integration.dt,
      Between(Rule::Bound::kOpen, 0.0, lift_duration, Rule::Bound::kClosed, "s",
              "(0 < dt <= t_B - t_A)"));
  if (p.integration.dt > lift_duration) {  // a default dt with a very short lift
    FailAtFirstPresent(context, {"integration.dt", "lift.t_B"},
                       "dt <= t_B - t_A = " + FormatNumber(lift_duration) + " s",
                       "dt = " + FormatNumber(p.integration.dt) + " s");
  }
  p.integration.output_dt = integration.Real(
      "output_dt", p.integration.output_dt,
      AtLeast(p.integration.dt, Rule::Bound::kClosed, "s", "(output_dt >= dt)"));
  if (p.integration.output_dt < p.integration.dt) {  // a default output_dt with a large dt
    FailAtFirstPresent(context, {"integration.output_dt", "integration.dt"},
                       "output_dt >= dt = " + FormatNumber(p.integration.dt) + " s",
                       "output_dt = " + FormatNumber(p.integration.output_dt) + " s");
  }

  // The naive trapezoid (DESIGN.md 5.1) accelerates the drum over [t_A, t_R] and decelerates it
  // over [t_H, t_B]: alpha'' = v / (r_b (t_R - t_A)) and -v / (r_b (t_B - t_H)) must be in bounds.
  if (ad.initial.empty()) {
    const double up = ad.rope_speed / (p.winch.radius * (p.lift.t_R - p.lift.t_A));
    const double down = -ad.rope_speed / (p.winch.radius * (p.lift.t_B - p.lift.t_H));
    if (up > ad.max || down < ad.min) {
      FailAtFirstPresent(
          context, {acceleration.Path("rope_speed"), acceleration.Path("max"),
                    acceleration.Path("min")},
          "a rope speed whose trapezoid drum accelerations v/(r_b (t_R - t_A)) and "
          "-v/(r_b (t_B - t_H)) lie in [min, max] = [" + FormatNumber(ad.min) + ", " +
              FormatNumber(ad.max) + "] (rad/s^2)",
          "rope_speed = " + FormatNumber(ad.rope_speed) + " m/s giving " + Short(up) +
              " and " + Short(down) + " rad/s^2",
          "lower rope_speed, widen [min, max], or give the nodal values in 'initial'");
    }
  }

  // Physical consistency at phi0, rigid geometry (MODELS.md 4.2): tip r_T = L (cos phi0, sin phi0).
  const double length = p.boom.Length();
  const Eigen::Vector2d tip = length * Eigen::Vector2d(std::cos(p.phi0), std::sin(p.phi0));
  const double tip_height = tip.y();
  const std::string at_phi0 = " at phi0 = " + Short(p.phi0 / kDegree) + " deg";
  {
    // Moment of the luffing-rope force about O per unit tension: r_T x e_L = (r_T x P_L)/|P_L - r_T|.
    const Eigen::Vector2d anchor = p.luffing.anchor;
    const double distance = (anchor - tip).norm();
    const double arm =
        distance > 0.0 ? (tip.x() * anchor.y() - tip.y() * anchor.x()) / distance : 0.0;
    const double min_arm = kMinLuffingArmRatio * length;
    if (!(arm > min_arm)) {
      std::string found = "anchor [" + FormatNumber(anchor.x()) + ", " +
                          FormatNumber(anchor.y()) + "] m with moment arm " +
                          Short(arm) + " m";
      found += arm < -min_arm ? ": it lies below the boom line, so a tension-only rope would "
                                "pull the boom down"
                              : ": it lies on the boom line, so the rope cannot hold the boom";
      FailAtFirstPresent(context, {"luffing_rope.anchor", "crane.phi0"},
                         "a luffing-rope anchor above the boom line, with a moment arm about the "
                         "foot pin > " + Short(min_arm) + " m" + at_phi0,
                         found, "the default anchor is [-5, 12] m (mast top behind the foot)");
    }
  }
  {
    const double crest = p.deck.mean_level + p.deck.heave_amplitude;
    if (!(crest < tip_height)) {
      FailAtFirstPresent(context, {"deck.mean_level", "deck.heave_amplitude", "crane.phi0"},
                         "a deck crest mean_level + heave_amplitude below the boom tip height "
                         "L sin(phi0) = " + Short(tip_height) + " m" + at_phi0,
                         "mean_level + heave_amplitude = " + Short(crest) + " m");
    }
  }
  {
    const double gap = (p.winch.drum - tip).norm();
    if (!(gap > kMinDrumTipDistanceRatio * length)) {
      FailAtFirstPresent(context, {"winch.drum", "crane.phi0"},
                         "a drum away from the boom tip [" + Short(tip.x()) + ", " +
                             Short(tip.y()) + "] m" + at_phi0,
                         "drum [" + FormatNumber(p.winch.drum.x()) + ", " +
                             FormatNumber(p.winch.drum.y()) + "] m, " + Short(gap) +
                             " m from the tip");
    }
  }
  if (!(p.lift.y_min < tip_height)) {
    FailAtFirstPresent(context, {"lift.y_min", "crane.phi0"},
                       "a target height below the boom tip height L sin(phi0) = " +
                           Short(tip_height) + " m" + at_phi0,
                       FormatNumber(p.lift.y_min) + " m");
  }
  return p;
}

rfe::BeamSpec ReadBeamOnly(Context& context, const toml::table& root) {
  const TableView top(context, &root, "", Position{1, 1}, kRootKeys);
  for (auto&& [key, node] : root) {  // the other tables: only their type is checked here
    if (!node.is_table()) {
      context.Fail(Valid(node.source().begin), std::string(key.str()),
                   "a table [" + std::string(key.str()) + "]", Describe(node));
    }
  }
  const toml::node* node = root.get("boom");
  if (node == nullptr) {
    context.Fail(Position{1, 1}, "boom", "a [boom] table with at least one [[boom.section]]",
                 "no [boom] table in the file");
  }
  return ReadBoom(top.Subtable("boom", kBoomKeys));
}

bool HasCrane(const toml::table& root) {
  for (auto&& [key, node] : root) {
    if (key.str() != "boom") return true;
  }
  return false;
}

}  // namespace

rfe::BeamSpec LoadBeamSpecFromString(std::string_view text, std::string_view source_name) {
  const std::string source(source_name);
  const toml::table root = Parse(text, source);
  Context context(source);
  return ReadBeamOnly(context, root);
}

rfe::BeamSpec LoadBeamSpec(const std::filesystem::path& path) {
  return LoadBeamSpecFromString(ReadInputFile(path), path.string());
}

crane::OnshoreCraneParams LoadOnshoreModelFromString(std::string_view text,
                                                     std::string_view source_name) {
  const std::string source(source_name);
  const toml::table root = Parse(text, source);
  Context context(source);
  return ReadOnshore(context, root);
}

crane::OnshoreCraneParams LoadOnshoreModel(const std::filesystem::path& path) {
  return LoadOnshoreModelFromString(ReadInputFile(path), path.string());
}

crane::OnshoreCraneParams LoadBuiltinOnshoreModel() {
  return LoadOnshoreModelFromString(kBuiltinModelToml, kBuiltinSourceName);
}

bool ModelHasCraneFromString(std::string_view text, std::string_view source_name) {
  return HasCrane(Parse(text, std::string(source_name)));
}

bool ModelHasCrane(const std::filesystem::path& path) {
  return ModelHasCraneFromString(ReadInputFile(path), path.string());
}

}  // namespace rfekit::tools

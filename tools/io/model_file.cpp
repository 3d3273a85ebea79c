#include "tools/io/model_file.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "rfe/rfe_model.h"
#include "tools/io/crane_kinds.h"
#include "tools/io/input_error.h"

namespace rfekit::io {
namespace {

using crane::FormatFloatLiteral;
using crane::FormatNumber;
using Rule = crane::NumberRule;
using Bound = crane::NumberRule::Bound;

// ---------------------------------------------------------------------------------------------
// Known keys of the common tables (docs/model-files.md lists them with units, defaults and
// ranges); each kind declares its own.

const std::vector<std::string> kCommonTables = {"boom", "crane", "objective", "constraint"};
const std::vector<std::string> kBoomKeys = {
    "elements",        "damping_ratio",        "sde_damping_time",
    "damping_model",   "modal_damping_ratios", "higher_mode_damping_ratio",
    "rayleigh_modes",  "rayleigh_damping_ratios", "section",
    "point_mass"};
// The damping models of rfe::DampingModel (in its order) and the keys each one takes.
const std::vector<std::string> kDampingModels = {"stiffness", "modal", "rayleigh"};
const std::vector<std::vector<std::string>> kDampingModelKeys = {
    {"damping_ratio", "sde_damping_time"},
    {"modal_damping_ratios", "higher_mode_damping_ratio"},
    {"rayleigh_modes", "rayleigh_damping_ratios"}};
const std::vector<std::string> kSectionKeys = {"length",   "EI",      "EI_lateral",
                                               "GJ",       "EA",      "mass_per_length",
                                               "elements", "overlap", "polar_inertia_per_length"};
const std::vector<std::string> kPointMassKeys = {"position", "mass", "inertia"};
const std::vector<std::string> kObjectiveKeys = {"functional", "channel", "window", "at"};
const std::vector<std::string> kConstraintKeys = {"name",  "functional", "channel", "window",
                                                  "at",    "max",        "min",     "scale",
                                                  "tolerance", "margin", "enabled", "description"};
// The statistics of crane/functional.h a model file may name (Statistic order, kCustom excluded).
const std::vector<std::string> kFunctionalNames = {"max", "min",  "max_abs", "value_at",
                                                   "abs_value_at", "rms", "integral"};
const std::string kDefaultKind = "onshore";

// Upper bound of the element count: the CLI's --elements range (a full RFE model of 1e5 sdes
// already needs minutes per lift; 2e9 made `rfekit modes` hang).
constexpr int kMaxElements = 100000;
constexpr std::size_t kMaxModalDampingRatios = 100;  // boom.modal_damping_ratios

using Position = toml::source_position;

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
                     std::move(key), std::move(expected), std::move(found), std::move(hint));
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

  // Fails at the first of `paths` given in the file (else at where the first one would be),
  // naming that key: for checks that involve several keys, the one the user wrote is the one to
  // fix.
  [[noreturn]] void FailAtFirstPresent(const std::vector<std::string>& paths, std::string expected,
                                       std::string found, std::string hint) const {
    for (const auto& p : paths) {
      if (Present(p)) Fail(Where(p), p, std::move(expected), std::move(found), std::move(hint));
    }
    Fail(Where(paths.front()), paths.front(), std::move(expected), std::move(found),
         std::move(hint));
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
// required key" it causes. Implements crane::ParameterTable for the kinds' loaders.
class TableView final : public crane::ParameterTable {
 public:
  // `display` names the table in messages ("[boom]", "[[boom.section]]"); empty: "[path]".
  // `known` empty with check_unknown false: no key check (the table is only looked into).
  TableView(Context& context, const toml::table* table, std::string path, Position position,
            const std::vector<std::string>& known, std::string display = {},
            bool check_unknown = true)
      : context_(context),
        table_(table),
        path_(std::move(path)),
        display_(display.empty() ? "[" + path_ + "]" : std::move(display)),
        position_(Valid(table != nullptr ? table->source().begin : position)) {
    if (table_ == nullptr || !check_unknown) return;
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

  const std::string& path() const override { return path_; }
  Position position() const { return position_; }
  bool present() const override { return table_ != nullptr; }
  std::string Path(std::string_view key) const override {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  bool Has(std::string_view key) const override {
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
                           std::string hint = {}) const override {
    const toml::node* node = table_ != nullptr ? table_->get(key) : nullptr;
    context_.Fail(node != nullptr ? Valid(node->source().begin) : position_, Path(key),
                  std::move(expected), std::move(found), std::move(hint));
  }

  [[noreturn]] void FailAtElement(std::string_view key, std::size_t index, std::string expected,
                                  std::string found, std::string hint = {}) const override {
    const toml::node* node = table_ != nullptr ? table_->get(key) : nullptr;
    Position p = node != nullptr ? Valid(node->source().begin) : position_;
    if (node != nullptr && node->as_array() != nullptr && index < node->as_array()->size()) {
      p = Valid(node->as_array()->get(index)->source().begin);
    }
    context_.Fail(p, Path(key) + "[" + std::to_string(index) + "]", std::move(expected),
                  std::move(found), std::move(hint));
  }

  [[noreturn]] void FailMissing(std::string_view key, const std::string& expected) const override {
    context_.Fail(position_, Path(key), expected, "nothing: the key is required in " + display_);
  }

  [[noreturn]] void FailAtFirstPresent(const std::vector<std::string>& paths, std::string expected,
                                       std::string found, std::string hint = {}) const override {
    context_.FailAtFirstPresent(paths, std::move(expected), std::move(found), std::move(hint));
  }

  std::optional<double> OptionalReal(std::string_view key, const Rule& rule) const override {
    const toml::node* node = Node(key);
    if (node == nullptr) return std::nullopt;
    return RealOf(*node, Path(key), rule);
  }

  // `max` bounds counts that size the model (elements, sub-intervals): a value above it would
  // overflow sums or make the run hang instead of failing (issue 7, found by review/fuzzing).
  std::optional<int> OptionalInteger(std::string_view key, int min, std::string_view what,
                                     int max) const override {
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

  bool Boolean(std::string_view key, bool fallback) const override {
    const toml::node* node = Node(key);
    if (node == nullptr) return fallback;
    const auto* b = node->as_boolean();
    if (b == nullptr) {
      context_.Fail(Valid(node->source().begin), Path(key), "a boolean (true or false)",
                    Describe(*node));
    }
    return b->get();
  }

  std::string String(std::string_view key, const std::string& fallback) const override {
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
  int Choice(std::string_view key, int fallback,
             const std::vector<std::string>& names) const override {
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
                        const std::string& unit) const override {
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
    const Rule rule = Rule::Any(unit);
    Eigen::Vector2d p;
    for (int i = 0; i < 2; ++i) {
      p[i] = RealOf(*a->get(static_cast<std::size_t>(i)),
                    Path(key) + "[" + std::to_string(i) + "]", rule);
    }
    return p;
  }

  // A list of numbers, each checked against `rule`.
  std::vector<double> RealList(std::string_view key, const std::vector<double>& fallback,
                               const Rule& rule) const override {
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
  TableView View(std::string_view key, const std::vector<std::string>& known) const {
    const toml::node* node = Node(key);
    if (node != nullptr && !node->is_table()) {
      context_.Fail(Valid(node->source().begin), Path(key), "a table [" + Path(key) + "]",
                    Describe(*node));
    }
    return TableView(context_, node != nullptr ? node->as_table() : nullptr, Path(key),
                     position_, known);
  }
  std::unique_ptr<crane::ParameterTable> Subtable(
      std::string_view key, const std::vector<std::string>& known) const override {
    return std::make_unique<TableView>(View(key, known));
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

  // A time: a number (s) or one of the crane's named times ("t_B").
  std::optional<double> OptionalTime(std::string_view key,
                                     const std::vector<crane::NamedTime>& times) const {
    const toml::node* node = Node(key);
    if (node == nullptr) return std::nullopt;
    if (node->is_integer() || node->is_floating_point()) {
      return RealOf(*node, Path(key), Rule::Any("s"));
    }
    const auto* s = node->as_string();
    if (s != nullptr) {
      for (const auto& t : times) {
        if (t.name == s->get()) return t.value;
      }
    }
    std::vector<std::string> names;
    for (const auto& t : times) names.push_back(t.name);
    context_.Fail(Valid(node->source().begin), Path(key),
                  "a time in s or a named time of the crane (" + Join(names) + ")",
                  Describe(*node), s != nullptr ? NearestNameHint(s->get(), names, "times") : "");
  }

  static std::string Join(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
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
      context_.Fail(Valid(node.source().begin), path, rule.ExpectedFor(v),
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
                             "invalid TOML: " + std::string(e.description()));
  }
}

// damping_model and the keys of the chosen model (docs/model-files.md, docs/rfe-model.md sec. 12);
// a key of another model is an error, so that no setting is silently ignored.
void ReadDampingModel(const TableView& boom, rfe::BeamSpec& spec) {
  const int model = boom.Choice("damping_model", 0, kDampingModels);
  spec.damping_model = static_cast<rfe::DampingModel>(model);
  for (std::size_t other = 0; other < kDampingModels.size(); ++other) {
    if (static_cast<int>(other) == model) continue;
    for (const std::string& key : kDampingModelKeys[other]) {
      if (!boom.Has(key)) continue;
      std::string own;
      for (const std::string& k : kDampingModelKeys[model]) own += (own.empty() ? "" : ", ") + k;
      boom.FailAt(key,
                  "only the keys of damping_model = \"" + kDampingModels[model] + "\" (" + own +
                      ")",
                  key + ", a key of damping_model = \"" + kDampingModels[other] + "\"",
                  "set damping_model = \"" + kDampingModels[other] + "\" or remove " + key);
    }
  }
  const Rule ratio = Rule::Between(Bound::kClosed, 0.0, 1.0, Bound::kOpen, "-",
                                   "(a modal damping ratio)");
  if (spec.damping_model == rfe::DampingModel::kModal) {
    if (!boom.Has("modal_damping_ratios")) {
      boom.FailMissing("modal_damping_ratios",
                       "the damping ratios of the lowest clamped modes, e.g. [0.02, 0.02, 0.03], "
                       "with damping_model = \"modal\"");
    }
    spec.modal_damping_ratios = boom.RealList("modal_damping_ratios", {}, ratio);
    if (spec.modal_damping_ratios.empty()) {
      boom.FailAt("modal_damping_ratios", "at least one damping ratio (of clamped mode 1)",
                  "an empty array");
    }
    // The model's build grows with the ratios given (Lanczos O(n r^2), the n x r correction): a
    // bound that no boom needs keeps a long list from exhausting time and memory.
    if (spec.modal_damping_ratios.size() > kMaxModalDampingRatios) {
      boom.FailAt("modal_damping_ratios",
                  "at most " + std::to_string(kMaxModalDampingRatios) +
                      " ratios (the lowest modes; higher_mode_damping_ratio bounds the rest)",
                  std::to_string(spec.modal_damping_ratios.size()) + " ratios");
    }
    const std::optional<double> zh = boom.OptionalReal("higher_mode_damping_ratio", ratio);
    if (!zh) {
      boom.FailMissing("higher_mode_damping_ratio",
                       "the bound on the damping ratio of every higher clamped mode, e.g. 0.05, "
                       "with damping_model = \"modal\"");
    }
    spec.higher_mode_damping_ratio = *zh;
  }
  if (spec.damping_model == rfe::DampingModel::kRayleigh) {
    const toml::node* modes = boom.Node("rayleigh_modes");
    if (modes == nullptr) {
      boom.FailMissing("rayleigh_modes", "two clamped modes i < j, e.g. [1, 3], with "
                                         "damping_model = \"rayleigh\"");
    }
    const auto* a = modes->as_array();
    const std::string expected = "two clamped mode numbers [i, j], integers 1 <= i < j";
    if (a == nullptr || a->size() != 2) {
      boom.FailAt("rayleigh_modes", expected,
                  a == nullptr ? Describe(*modes)
                               : "an array of " + std::to_string(a->size()) + " values");
    }
    for (std::size_t k = 0; k < 2; ++k) {
      const auto* v = a->get(k)->as_integer();
      if (v == nullptr || v->get() < 1 || v->get() > kMaxElements) {
        boom.FailAtElement("rayleigh_modes", k, "a clamped mode number, an integer in [1, " +
                                                    std::to_string(kMaxElements) + "]",
                           Describe(*a->get(k)));
      }
      spec.rayleigh_modes[k] = static_cast<int>(v->get());
    }
    if (spec.rayleigh_modes[0] >= spec.rayleigh_modes[1]) {
      boom.FailAt("rayleigh_modes", expected,
                  "[" + std::to_string(spec.rayleigh_modes[0]) + ", " +
                      std::to_string(spec.rayleigh_modes[1]) + "]");
    }
    if (!boom.Has("rayleigh_damping_ratios")) {
      boom.FailMissing("rayleigh_damping_ratios",
                       "the damping ratios of the two rayleigh_modes, e.g. [0.02, 0.02]");
    }
    const std::vector<double> z = boom.RealList("rayleigh_damping_ratios", {}, ratio);
    if (z.size() != 2) {
      boom.FailAt("rayleigh_damping_ratios", "two damping ratios, one per rayleigh_modes entry",
                  std::to_string(z.size()) + (z.size() == 1 ? " value" : " values"));
    }
    spec.rayleigh_damping_ratios = {z[0], z[1]};
  }
}

rfe::BeamSpec ReadBoom(const TableView& boom) {
  rfe::BeamSpec spec;  // BeamSpec defaults for what the file leaves out
  ReadDampingModel(boom, spec);
  spec.damping_ratio = boom.OptionalReal(
      "damping_ratio", Rule::Between(Bound::kClosed, 0.0, 1.0, Bound::kOpen, "-",
                               "(zeta of the first clamped bending mode)"));
  spec.sde_damping_time = boom.OptionalReal("sde_damping_time", Rule::NonNegative("s"));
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
    section.length = s.RequiredReal("length", Rule::Positive("m"));
    section.EI = s.RequiredReal("EI", Rule::Positive("N m^2"));
    section.EI_lateral = s.OptionalReal("EI_lateral", Rule::Positive("N m^2"));
    section.GJ = s.OptionalReal("GJ", Rule::Positive("N m^2"));
    section.EA = s.OptionalReal("EA", Rule::Positive("N"));
    section.mass_per_length = s.RequiredReal("mass_per_length", Rule::NonNegative("kg/m"));
    section.polar_inertia_per_length =
        s.OptionalReal("polar_inertia_per_length", Rule::NonNegative("kg m"));
    section.elements = s.Integer("elements", 0, 1, "segments of this section", kMaxElements);
    // A telescopic section reaches this far back into the previous one: less than both lengths.
    section.overlap = s.Real("overlap", 0.0, Rule::NonNegative("m"));
    if (section.overlap > 0.0) {
      if (i == 0) {
        s.FailAt("overlap", "0 for the first section (it starts at the boom's foot)",
                 FormatNumber(section.overlap) + " m");
      }
      const double shorter = std::min(section.length, spec.sections.back().length);
      if (!(section.overlap < shorter)) {
        s.FailAt("overlap",
                 "less than this section's length and the previous one's, " +
                     FormatNumber(shorter) + " m",
                 FormatNumber(section.overlap) + " m");
      }
    }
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
          "position", Rule::Between(Bound::kClosed, 0.0, length, Bound::kClosed, "m",
                              "(from the foot; the boom is " + FormatNumber(length) + " m long)"));
      pm.mass = m.RequiredReal("mass", Rule::NonNegative("kg"));
      pm.inertia = m.Real("inertia", pm.inertia, Rule::NonNegative("kg m^2"));
      spec.point_masses.push_back(pm);
    }
  }
  // The division's own checks (a tip rfe with no mass makes the mass matrix singular), reported
  // at the key to change: the last section's mass_per_length.
  try {
    static_cast<void>(rfe::RfeModel::Build(spec));
  } catch (const std::invalid_argument& e) {
    std::string why = e.what();
    // The damping model's checks that need the clamped modes (more ratios than modes, a Rayleigh
    // pair that needs a negative coefficient), at the key that set them.
    for (const std::string key :
         {"modal_damping_ratios", "rayleigh_modes", "rayleigh_damping_ratios"}) {
      if (why.rfind("boom." + key, 0) == 0) {
        boom.FailAt(key, "a damping model that the boom's clamped modes allow", why);
      }
    }
    if (why.rfind("boom: ", 0) == 0) why = why.substr(6);
    if (why.find("has no mass") == std::string::npos) {
      boom.FailAt("section", "a boom the RFE division accepts", why);
    }
    boom.Element(*sections, "section", sections->size() - 1, kSectionKeys)
        .FailAt("mass_per_length",
                "a boom whose last rfe has mass (mass_per_length > 0 in the last section, or a "
                "point mass in its last segment)",
                why);
  }
  return spec;
}

// ---------------------------------------------------------------------------------------------
// [objective] and [[constraint]]: functionals over the kind's output channels.

// "[t_A, t_B)": an interval of times (s, or the crane's named times), closed or half-open.
crane::TimeWindow ReadWindow(const TableView& t, const std::vector<crane::NamedTime>& times) {
  const toml::node* node = t.Node("window");
  if (node == nullptr) return crane::TimeWindow::All();
  std::vector<std::string> names;
  for (const auto& nt : times) names.push_back(nt.name);
  const std::string expected = "an interval \"[from, to]\" or \"[from, to)\" of times in s or "
                               "named times of the crane (" + TableView::Join(names) + ")";
  const auto* s = node->as_string();
  if (s == nullptr) t.FailAt("window", expected, Describe(*node));
  const auto trim = [](std::string v) {
    const auto a = v.find_first_not_of(" \t");
    const auto b = v.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : v.substr(a, b - a + 1);
  };
  const std::string text = trim(s->get());
  const auto comma = text.find(',');
  if (text.size() < 5 || text.front() != '[' || (text.back() != ']' && text.back() != ')') ||
      comma == std::string::npos) {
    t.FailAt("window", expected, Describe(*node));
  }
  const auto time_of = [&](const std::string& word) {
    for (const auto& nt : times) {
      if (nt.name == word) return nt.value;
    }
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (word.empty() || end != word.c_str() + word.size() || !std::isfinite(v)) {
      t.FailAt("window", expected, Describe(*node),
               word.empty() ? "" : "'" + word + "' is neither a number nor a named time");
    }
    return v;
  };
  crane::TimeWindow w;
  w.begin = time_of(trim(text.substr(1, comma - 1)));
  w.end = time_of(trim(text.substr(comma + 1, text.size() - comma - 2)));
  w.end_open = text.back() == ')';
  if (!(w.begin <= w.end)) {
    t.FailAt("window", "an interval with from <= to", Describe(*node));
  }
  return w;
}

// 'one of "max", "min", ...'
std::string FunctionalNames() {
  std::string s = "one of";
  for (size_t i = 0; i < kFunctionalNames.size(); ++i) {
    s += (i == 0 ? " \"" : ", \"") + kFunctionalNames[i] + "\"";
  }
  return s;
}

// The functional of an [objective] or [[constraint]] table, when it gives one.
std::optional<crane::FunctionalSpec> ReadFunctional(const TableView& t,
                                                    const crane::CraneDefinition& definition) {
  const bool any = t.Has("functional") || t.Has("channel") || t.Has("window") || t.Has("at");
  if (!any) return std::nullopt;
  if (!t.Has("functional")) {
    t.FailMissing("functional", FunctionalNames() + " with channel (and window or at)");
  }
  const int statistic = t.Choice("functional", 0, kFunctionalNames);
  const crane::ChannelTable& outputs = definition.Outputs();
  if (!t.Has("channel")) {
    t.FailMissing("channel", "an output channel of the " + std::string(definition.Kind()) +
                                 " crane (" + TableView::Join(outputs.Names()) + ")");
  }
  crane::FunctionalSpec f;
  f.statistic = static_cast<crane::Statistic>(statistic);
  f.channel = t.String("channel", "");
  if (!outputs.Find(f.channel)) {
    t.FailAt("channel",
             "an output channel of the " + std::string(definition.Kind()) + " crane (" +
                 TableView::Join(outputs.Names()) + ")",
             "\"" + f.channel + "\"", NearestNameHint(f.channel, outputs.Names(), "channels"));
  }
  const std::vector<crane::NamedTime> times = definition.Times();
  const bool at_time = f.statistic == crane::Statistic::kValueAt ||
                       f.statistic == crane::Statistic::kAbsValueAt;
  if (at_time) {
    if (t.Has("window")) t.FailAt("window", "no window for " + kFunctionalNames[statistic] + " (give at)", "a window");
    const auto at = t.OptionalTime("at", times);
    if (!at) t.FailMissing("at", "the time of " + kFunctionalNames[statistic] + " (s or a named time)");
    f.window = crane::TimeWindow::Closed(*at, *at);
  } else {
    if (t.Has("at")) t.FailAt("at", "no at for " + kFunctionalNames[statistic] + " (give window)", "a time");
    f.window = ReadWindow(t, times);
  }
  return f;
}

void ReadCriteria(Context& context, const TableView& top, crane::CraneDefinition* definition) {
  crane::CriteriaOverrides overrides;
  const TableView objective = top.View("objective", kObjectiveKeys);
  if (objective.present()) {
    overrides.objective = ReadFunctional(objective, *definition);
    if (!overrides.objective) {
      objective.FailMissing("functional", FunctionalNames() + " with channel (and window or at)");
    }
  }
  std::set<std::string> defaults;  // the kind's constraint names, in any variant
  for (const std::string& v : definition->Variants()) {
    for (const auto& c : definition->DefaultCriteria(v).constraints) defaults.insert(c.name);
  }
  std::set<std::string> seen;
  if (const toml::array* list = top.TableArray("constraint")) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      const TableView t = top.Element(*list, "constraint", i, kConstraintKeys);
      crane::ConstraintOverride o;
      if (!t.Has("name")) t.FailMissing("name", "the constraint's name (a default's, to change it)");
      o.name = t.String("name", "");
      if (!seen.insert(o.name).second) {
        t.FailAt("name", "a name not used by another [[constraint]]", "\"" + o.name + "\"");
      }
      const bool is_default = defaults.count(o.name) > 0;
      o.remove = !t.Boolean("enabled", true);
      o.functional = ReadFunctional(t, *definition);
      if (t.Has("max") && t.Has("min")) {
        t.FailAt("min", "one of max (value <= max) and min (value >= min)", "both");
      }
      if (const auto v = t.OptionalReal("max", Rule::Any("unit of the value"))) {
        o.bound = crane::Bound::kUpper;
        o.limit = v;
      } else if (const auto w = t.OptionalReal("min", Rule::Any("unit of the value"))) {
        o.bound = crane::Bound::kLower;
        o.limit = w;
      }
      o.scale = t.OptionalReal("scale", Rule::Positive("unit of the value"));
      o.tolerance = t.OptionalReal("tolerance", Rule::NonNegative("unit of the value"));
      o.margin = t.OptionalReal("margin", Rule::NonNegative("unit of the value"));
      if (t.Has("description")) o.description = t.String("description", "");
      if (!is_default && !o.remove) {
        const std::string known = defaults.empty() ? std::string("none")
                                                   : TableView::Join({defaults.begin(), defaults.end()});
        if (!o.functional) {
          t.FailMissing("functional", "a functional and channel for a new constraint (the " +
                                          std::string(definition->Kind()) +
                                          " crane's own constraints: " + known + ")");
        }
        if (!o.bound) t.FailMissing("max", "a bound max = ... or min = ... for a new constraint");
      } else if (!is_default && o.remove) {
        t.FailAt("name", "the name of one of the crane's constraints to disable (" +
                             TableView::Join({defaults.begin(), defaults.end()}) + ")",
                 "\"" + o.name + "\"", NearestNameHint(o.name, {defaults.begin(), defaults.end()}, "constraints"));
      }
      overrides.constraints.push_back(std::move(o));
    }
  }
  definition->set_overrides(std::move(overrides));
  // The overrides must give valid criteria in every variant.
  for (const std::string& v : definition->Variants()) {
    try {
      (void)definition->CriteriaFor(v);
    } catch (const std::invalid_argument& e) {
      context.Fail(top.position(), "constraint", "criteria that fit the crane",
                   std::string(e.what()));
    }
  }
}

// The root tables any registered kind may have (for files that are only looked into).
std::vector<std::string> AllRootTables() {
  std::vector<std::string> tables = {"boom", "crane"};
  for (const CraneKindEntry& e : CraneKinds()) {
    for (const std::string& t : e.tables) {
      bool known = false;
      for (const auto& k : tables) known = known || k == t;
      if (!known) tables.push_back(t);
    }
  }
  tables.push_back("objective");
  tables.push_back("constraint");
  return tables;
}

std::unique_ptr<crane::CraneDefinition> ReadModel(Context& context, const toml::table& root) {
  // The kind first: it decides which tables the file may have.
  std::vector<CraneKindEntry> kinds = CraneKinds();
  std::vector<std::string> kind_names;
  for (const auto& e : kinds) kind_names.push_back(e.kind);
  const toml::node* crane_node = root.get("crane");
  const TableView crane_table(context, crane_node != nullptr ? crane_node->as_table() : nullptr,
                              "crane", Position{1, 1}, {}, {}, /*check_unknown=*/false);
  if (crane_node != nullptr && !crane_node->is_table()) {
    context.Fail(Valid(crane_node->source().begin), "crane", "a table [crane]",
                 Describe(*crane_node));
  }
  int kind_index = 0;
  for (size_t i = 0; i < kinds.size(); ++i) {
    if (kinds[i].kind == kDefaultKind) kind_index = static_cast<int>(i);
  }
  kind_index = crane_table.Choice("kind", kind_index, kind_names);
  const CraneKindEntry& entry = kinds[static_cast<size_t>(kind_index)];

  std::vector<std::string> known = {"boom", "crane"};
  for (const auto& t : entry.tables) known.push_back(t);
  known.push_back("objective");
  known.push_back("constraint");
  const TableView top(context, &root, "", Position{1, 1}, known);

  const TableView boom = top.View("boom", kBoomKeys);
  std::optional<rfe::BeamSpec> spec;
  if (boom.present()) spec = ReadBoom(boom);
  std::unique_ptr<crane::CraneDefinition> definition =
      entry.load(top, spec ? &*spec : nullptr);
  if (definition == nullptr) {
    throw std::logic_error("the loader of crane kind '" + entry.kind + "' returned nothing");
  }
  ReadCriteria(context, top, definition.get());
  return definition;
}

rfe::BeamSpec ReadBeamOnly(Context& context, const toml::table& root) {
  const TableView top(context, &root, "", Position{1, 1}, AllRootTables());
  for (auto&& [key, node] : root) {  // the other tables: only their type is checked here
    if (!node.is_table() && !node.is_array_of_tables()) {
      context.Fail(Valid(node.source().begin), std::string(key.str()),
                   "a table [" + std::string(key.str()) + "]", Describe(node));
    }
  }
  const toml::node* node = root.get("boom");
  if (node == nullptr) {
    context.Fail(Position{1, 1}, "boom", "a [boom] table with at least one [[boom.section]]",
                 "no [boom] table in the file");
  }
  return ReadBoom(top.View("boom", kBoomKeys));
}

bool HasCrane(const toml::table& root) {
  for (auto&& [key, node] : root) {
    if (key.str() != "boom") return true;
  }
  return false;
}

}  // namespace

LoadedModel LoadModelFromString(std::string_view text, std::string_view source_name) {
  LoadedModel m;
  m.source = std::string(source_name);
  m.text = std::string(text);
  const toml::table root = Parse(text, m.source);
  Context context(m.source);
  m.crane = ReadModel(context, root);
  return m;
}

LoadedModel LoadModel(const std::filesystem::path& path) {
  return LoadModelFromString(ReadInputFile(path), path.string());
}

LoadedModel LoadBuiltinModel() { return LoadModelFromString(kBuiltinModelToml, kBuiltinSourceName); }

rfe::BeamSpec LoadBeamSpecFromString(std::string_view text, std::string_view source_name) {
  const std::string source(source_name);
  const toml::table root = Parse(text, source);
  Context context(source);
  return ReadBeamOnly(context, root);
}

rfe::BeamSpec LoadBeamSpec(const std::filesystem::path& path) {
  return LoadBeamSpecFromString(ReadInputFile(path), path.string());
}

bool ModelHasCraneFromString(std::string_view text, std::string_view source_name) {
  return HasCrane(Parse(text, std::string(source_name)));
}

bool ModelHasCrane(const std::filesystem::path& path) {
  return ModelHasCraneFromString(ReadInputFile(path), path.string());
}

}  // namespace rfekit::io

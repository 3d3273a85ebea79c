#pragma once
// How a crane kind reads its parameters from a model file without knowing the file format
// (docs/model-files.md): the kind's loader, in its own folder under crane/, reads typed values
// through this interface; the model-file layer (tools/io) implements it over TOML and turns every
// problem into an error that names the file, line, column and key, what was expected (with its
// unit) and what was found. Unknown keys are rejected by the implementation when a table is
// opened with its list of known keys.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace rfekit::crane {

// What a valid number is: optional lower/upper bounds, open or closed, a unit, and a note.
struct NumberRule {
  enum class Bound { kNone, kOpen, kClosed };
  Bound lower = Bound::kNone;
  double lo = 0.0;
  Bound upper = Bound::kNone;
  double hi = 0.0;
  std::string unit;  // "-" for dimensionless
  std::string note;  // appended to the expectation, e.g. "(the boom length)"

  // Finite, within the bounds, and within the physical range of its unit (PhysicalLimit).
  bool Accepts(double v) const;
  // "a positive number (N m^2)", "a number in [0, 1) (-) (zeta of ...)".
  std::string Expected() const;
  // Expected(), and for a finite value beyond the physical range of the unit, that range.
  std::string ExpectedFor(double v) const;

  static NumberRule Any(std::string unit);
  static NumberRule Between(Bound lower, double lo, double hi, Bound upper, std::string unit,
                            std::string note = {});
  static NumberRule AtLeast(double lo, Bound lower, std::string unit, std::string note = {});
  static NumberRule Positive(std::string unit);
  static NumberRule NonNegative(std::string unit);
};

// The largest magnitude a model file may give a quantity of `unit` (docs/model-files.md,
// "Physical ranges"): far beyond any crane (a boom of 10 km, a load of 1e9 kg), but small enough
// that sums and products of a model's values stay finite (two sections of 1e308 m made the boom
// length infinite). 1e15 for a unit not in the table.
double PhysicalLimit(std::string_view unit);

// One table of a model file (possibly absent: then every read gives its fallback). Keys are
// relative to the table; Path() gives the full key path for messages ("deck.heave_phase").
class ParameterTable {
 public:
  virtual ~ParameterTable() = default;

  virtual bool present() const = 0;
  virtual const std::string& path() const = 0;
  virtual std::string Path(std::string_view key) const = 0;
  virtual bool Has(std::string_view key) const = 0;

  // A sub-table [path.key] with its known keys (unknown ones are errors); absent -> absent view.
  virtual std::unique_ptr<ParameterTable> Subtable(std::string_view key,
                                                   const std::vector<std::string>& known) const = 0;

  virtual std::optional<double> OptionalReal(std::string_view key, const NumberRule& rule) const = 0;
  double Real(std::string_view key, double fallback, const NumberRule& rule) const {
    return OptionalReal(key, rule).value_or(fallback);
  }
  double RequiredReal(std::string_view key, const NumberRule& rule) const;
  // Integers >= min (and <= max: counts that size a model); `what` says what they count.
  virtual std::optional<int> OptionalInteger(std::string_view key, int min, std::string_view what,
                                             int max) const = 0;
  int Integer(std::string_view key, int fallback, int min, std::string_view what,
              int max = 2147483647) const {
    return OptionalInteger(key, min, what, max).value_or(fallback);
  }
  virtual bool Boolean(std::string_view key, bool fallback) const = 0;
  virtual std::string String(std::string_view key, const std::string& fallback) const = 0;
  // A string out of a fixed set of names; its index, or `fallback` when absent.
  virtual int Choice(std::string_view key, int fallback,
                     const std::vector<std::string>& names) const = 0;
  // A point [x, y] of two finite numbers (unit).
  virtual Eigen::Vector2d Point(std::string_view key, const Eigen::Vector2d& fallback,
                                const std::string& unit) const = 0;
  // A list of numbers, each checked against `rule`.
  virtual std::vector<double> RealList(std::string_view key, const std::vector<double>& fallback,
                                       const NumberRule& rule) const = 0;

  // Errors at the value of `key` (or at the table when it is absent), at element `index` of a
  // list, or for a missing required key.
  [[noreturn]] virtual void FailAt(std::string_view key, std::string expected, std::string found,
                                   std::string hint = {}) const = 0;
  [[noreturn]] virtual void FailAtElement(std::string_view key, std::size_t index,
                                          std::string expected, std::string found,
                                          std::string hint = {}) const = 0;
  [[noreturn]] virtual void FailMissing(std::string_view key, const std::string& expected) const = 0;
  // For checks that involve several keys: fails at the first of `paths` (full key paths) given
  // in the file, else where the first would be — the key the user wrote is the one to fix.
  [[noreturn]] virtual void FailAtFirstPresent(const std::vector<std::string>& paths,
                                               std::string expected, std::string found,
                                               std::string hint = {}) const = 0;
};

// Numbers in messages. FormatNumber: shortest round-trip form ("0.05", "1.8", "3e+08" becomes
// "3e8"). FormatFloatLiteral: the same, but always reads as a float ("60.0", "-3.0e8").
std::string FormatNumber(double value);
// The same with at most `significant_digits` digits (for derived quantities: "25.9808").
std::string FormatNumber(double value, int significant_digits);
std::string FormatFloatLiteral(double value);

// Throws std::invalid_argument("<field> must be <rule>, got <got>") unless `ok`: the check of a
// kind's parameters when a model is built from them (a model file's loader names the line).
void RequireParameter(bool ok, const std::string& field, const std::string& rule, double got);

}  // namespace rfekit::crane

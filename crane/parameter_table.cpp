#include "crane/parameter_table.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace rfekit::crane {

double PhysicalLimit(std::string_view unit) {
  struct Range {
    std::string_view unit;
    double limit;
  };
  static constexpr std::array<Range, 18> kRanges = {{
      {"m", 1e4},        {"kg", 1e9},        {"kg/m", 1e6},     {"kg m^2", 1e12},
      {"N", 1e12},       {"N m^2", 1e16},    {"N/m", 1e14},     {"N s/m", 1e12},
      {"N m s", 1e12},   {"s", 1e6},         {"m/s", 1e4},      {"m/s^2", 1e5},
      {"rad/s", 1e5},    {"rad/s^2", 1e7},   {"degrees", 1e5},  {"rad", 1e4},
      {"Hz", 1e5},       {"N m", 1e12},
  }};
  for (const auto& r : kRanges) {
    if (r.unit == unit) return r.limit;
  }
  return 1e15;
}

bool NumberRule::Accepts(double v) const {
  if (!std::isfinite(v)) return false;
  if (std::abs(v) > PhysicalLimit(unit)) return false;
  if (lower == Bound::kOpen && !(v > lo)) return false;
  if (lower == Bound::kClosed && !(v >= lo)) return false;
  if (upper == Bound::kOpen && !(v < hi)) return false;
  if (upper == Bound::kClosed && !(v <= hi)) return false;
  return true;
}

std::string NumberRule::Expected() const {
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

std::string NumberRule::ExpectedFor(double v) const {
  std::string s = Expected();
  const double limit = PhysicalLimit(unit);
  if (std::isfinite(v) && std::abs(v) > limit) {
    s += ", at most " + FormatNumber(limit) + " in magnitude (the physical range of " +
         (unit == "-" ? std::string("dimensionless values") : "values in " + unit) + ")";
  }
  return s;
}

NumberRule NumberRule::Any(std::string unit) {
  NumberRule r;
  r.unit = std::move(unit);
  return r;
}

NumberRule NumberRule::Between(Bound lower, double lo, double hi, Bound upper, std::string unit,
                               std::string note) {
  NumberRule r;
  r.lower = lower;
  r.lo = lo;
  r.upper = upper;
  r.hi = hi;
  r.unit = std::move(unit);
  r.note = std::move(note);
  return r;
}

NumberRule NumberRule::AtLeast(double lo, Bound lower, std::string unit, std::string note) {
  return Between(lower, lo, 0.0, Bound::kNone, std::move(unit), std::move(note));
}

NumberRule NumberRule::Positive(std::string unit) {
  return AtLeast(0.0, Bound::kOpen, std::move(unit));
}

NumberRule NumberRule::NonNegative(std::string unit) {
  return AtLeast(0.0, Bound::kClosed, std::move(unit));
}

double ParameterTable::RequiredReal(std::string_view key, const NumberRule& rule) const {
  const auto v = OptionalReal(key, rule);
  if (!v) FailMissing(key, rule.Expected());
  return *v;
}

namespace {

// "3e+08" -> "3e8", "1e-05" -> "1e-5": the way TOML files and engineers write exponents.
std::string TidyExponent(std::string s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  const std::string mantissa = s.substr(0, e);
  std::string exponent = s.substr(e + 1);
  bool negative = false;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    negative = exponent[0] == '-';
    exponent.erase(0, 1);
  }
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}

std::string NonFinite(double value) {
  if (std::isnan(value)) return "nan";
  return value > 0 ? "inf" : "-inf";
}

}  // namespace

std::string FormatNumber(double value) {
  if (!std::isfinite(value)) return NonFinite(value);
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return TidyExponent(std::string(buffer.data(), result.ptr));
}

std::string FormatNumber(double value, int significant_digits) {
  if (!std::isfinite(value)) return NonFinite(value);
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::general, significant_digits);
  return TidyExponent(std::string(buffer.data(), result.ptr));
}

void RequireParameter(bool ok, const std::string& field, const std::string& rule, double got) {
  if (!ok) throw std::invalid_argument(field + " must be " + rule + ", got " + FormatNumber(got, 6));
}

std::string FormatFloatLiteral(double value) {
  std::string s = FormatNumber(value);
  if (s.find_first_of(".ni") != std::string::npos) return s;  // has a point, or nan/inf
  const auto e = s.find('e');
  if (e == std::string::npos) return s + ".0";
  return s.substr(0, e) + ".0" + s.substr(e);
}

}  // namespace rfekit::crane

// RFE discretisation of a planar beam (docs/rfe-model.md sec. 1-3) and its linear clamped
// matrices (sec. 5). The formulas are sums over the rigid rfes; see rfe_model.h for the notation.
#include "rfe/rfe_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rfekit::rfe {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

[[noreturn]] void Fail(const std::string& field, const std::string& rule, double got) {
  throw std::invalid_argument(field + " must be " + rule + ", got " + Num(got));
}

void RequirePositive(const std::string& field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) Fail(field, "> 0", v);
}

void RequireNonNegative(const std::string& field, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) Fail(field, ">= 0", v);
}

// Section s reaches `overlap` back into section s-1 (docs/rfe-model.md sec. 13): the first starts
// at the foot, and an overlap shorter than both sections keeps every start and every end
// increasing outwards (each section sticks out of the previous one).
void ValidateOverlap(const BeamSpec& spec, size_t s) {
  const BeamSection& sec = spec.sections[s];
  const std::string field = "boom.section[" + std::to_string(s) + "].overlap";
  RequireNonNegative(field, sec.overlap);
  if (s == 0) {
    if (sec.overlap != 0.0) Fail(field, "0 (the first section starts at the foot)", sec.overlap);
    return;
  }
  const double previous = spec.sections[s - 1].length;
  if (!(sec.overlap < sec.length && sec.overlap < previous)) {
    throw std::invalid_argument(field + " = " + Num(sec.overlap) +
                                " m must be less than the section's length " + Num(sec.length) +
                                " m and the previous section's " + Num(previous) + " m");
  }
}

// With overlaps the segments are shared among the profile's intervals, several of which belong
// to two sections, so a count of one section's own has no meaning there.
void ValidateTelescopicElements(const BeamSpec& spec) {
  size_t overlapping = spec.sections.size();
  for (size_t s = 0; s < spec.sections.size(); ++s) {
    if (spec.sections[s].overlap > 0.0) overlapping = s;
  }
  if (overlapping == spec.sections.size()) return;
  for (size_t s = 0; s < spec.sections.size(); ++s) {
    if (spec.sections[s].elements == 0) continue;
    throw std::invalid_argument(
        "boom.section[" + std::to_string(s) + "].elements = " +
        std::to_string(spec.sections[s].elements) + " cannot be used on a telescopic boom (" +
        "boom.section[" + std::to_string(overlapping) + "].overlap = " +
        Num(spec.sections[overlapping].overlap) +
        " m): leave it out and set boom.elements, which is shared among the overlap intervals");
  }
}

void Validate(const BeamSpec& spec) {
  if (spec.sections.empty()) {
    throw std::invalid_argument("boom.section must list at least one section, got none");
  }
  if (spec.elements < 1) Fail("boom.elements", ">= 1", spec.elements);
  for (size_t s = 0; s < spec.sections.size(); ++s) {
    const BeamSection& sec = spec.sections[s];
    const std::string p = "boom.section[" + std::to_string(s) + "].";
    RequirePositive(p + "length", sec.length);
    RequirePositive(p + "EI", sec.EI);
    if (sec.EI_lateral) RequirePositive(p + "EI_lateral", *sec.EI_lateral);
    if (sec.GJ) RequirePositive(p + "GJ", *sec.GJ);
    if (sec.EA) RequirePositive(p + "EA", *sec.EA);
    RequireNonNegative(p + "mass_per_length", sec.mass_per_length);
    if (sec.elements < 0) Fail(p + "elements", ">= 0 (0 = share of boom.elements)", sec.elements);
    if (sec.polar_inertia_per_length) {
      RequireNonNegative(p + "polar_inertia_per_length", *sec.polar_inertia_per_length);
    }
    ValidateOverlap(spec, s);
  }
  ValidateTelescopicElements(spec);
  const double length = spec.Length();
  for (size_t k = 0; k < spec.point_masses.size(); ++k) {
    const PointMass& pm = spec.point_masses[k];
    const std::string p = "boom.point_mass[" + std::to_string(k) + "].";
    if (!(pm.position >= 0.0 && pm.position <= length)) {
      Fail(p + "position", "in [0, L = " + Num(length) + "] m", pm.position);
    }
    RequireNonNegative(p + "mass", pm.mass);
    RequireNonNegative(p + "inertia", pm.inertia);
  }
  if (spec.damping_ratio && spec.sde_damping_time) {
    throw std::invalid_argument(
        "boom.damping_ratio and boom.sde_damping_time are exclusive: set only one of them");
  }
  if (spec.damping_ratio && !(*spec.damping_ratio >= 0.0 && *spec.damping_ratio < 1.0)) {
    Fail("boom.damping_ratio", "in [0, 1)", *spec.damping_ratio);
  }
  if (spec.sde_damping_time) RequireNonNegative("boom.sde_damping_time", *spec.sde_damping_time);
  const auto ratio = [](const std::string& field, double v) {
    if (!(v >= 0.0 && v < 1.0)) Fail(field, "in [0, 1)", v);
  };
  if (spec.damping_model != DampingModel::kStiffness) {
    if (spec.damping_ratio || spec.sde_damping_time) {
      throw std::invalid_argument(
          "boom.damping_ratio and boom.sde_damping_time belong to the stiffness damping model: "
          "leave them out with the modal or Rayleigh model");
    }
  }
  if (spec.damping_model == DampingModel::kModal) {
    for (size_t k = 0; k < spec.modal_damping_ratios.size(); ++k) {
      ratio("boom.modal_damping_ratios[" + std::to_string(k) + "]", spec.modal_damping_ratios[k]);
    }
    ratio("boom.higher_mode_damping_ratio", spec.higher_mode_damping_ratio);
  }
  if (spec.damping_model == DampingModel::kRayleigh) {
    for (size_t k = 0; k < 2; ++k) {
      ratio("boom.rayleigh_damping_ratios[" + std::to_string(k) + "]",
            spec.rayleigh_damping_ratios[k]);
    }
  }
}

// Mass, first and second moment of the beam's distributed mass over [a, b], moments taken about
// a (so that the centroidal inertia is computed without cancellation of large terms).
struct Moments {
  double m = 0.0;   // kg
  double s = 0.0;   // kg m, int (x - a) dm
  double j = 0.0;   // kg m^2, int (x - a)^2 dm
};

// Over the profile's intervals (the summed mass per length of the overlaps included).
Moments Integrate(const BeamProfile& profile, double a, double b) {
  Moments mo;
  for (const ProfileInterval& in : profile.Intervals()) {
    const double p = std::max(a, in.x_begin);
    const double q = std::min(b, in.x_end);
    if (q > p) {
      const double mu = in.mass_per_length;
      const double u = p - a;
      const double w = q - a;
      mo.m += mu * (w - u);
      mo.s += mu * (w * w - u * u) / 2.0;
      mo.j += mu * (w * w * w - u * u * u) / 3.0;
    }
  }
  return mo;
}

}  // namespace

std::vector<int> ShareByLength(int elements, const std::vector<double>& lengths,
                               const std::vector<int>& fixed) {
  const size_t ns = lengths.size();
  std::vector<int> counts(ns, 0);
  int explicit_total = 0;
  double free_length = 0.0;
  std::vector<size_t> free;
  for (size_t s = 0; s < ns; ++s) {
    if (fixed[s] > 0) {
      counts[s] = fixed[s];
      explicit_total += counts[s];
    } else {
      free.push_back(s);
      free_length += lengths[s];
    }
  }
  if (free.empty()) return counts;
  const int total = std::max(elements - explicit_total, static_cast<int>(free.size()));
  std::vector<double> ideal(ns, 0.0);
  int sum = 0;
  for (size_t s : free) {
    ideal[s] = total * lengths[s] / free_length;
    counts[s] = std::max(1, static_cast<int>(std::floor(ideal[s])));
    sum += counts[s];
  }
  // Largest remainder: hand out the missing ones to the largest ideal - count (first on ties);
  // if the "at least one" rule overshot, take back from the smallest remainders with count > 1.
  while (sum < total) {
    size_t best = free.front();
    for (size_t s : free) {
      if (ideal[s] - counts[s] > ideal[best] - counts[best]) best = s;
    }
    ++counts[best];
    ++sum;
  }
  while (sum > total) {
    size_t worst = ns;
    for (size_t s : free) {
      if (counts[s] > 1 && (worst == ns || ideal[s] - counts[s] < ideal[worst] - counts[worst])) {
        worst = s;
      }
    }
    --counts[worst];
    --sum;
  }
  return counts;
}

std::vector<int> DistributeElements(const BeamSpec& spec) {
  std::vector<double> lengths;
  std::vector<int> fixed;
  for (const BeamSection& sec : spec.sections) {
    lengths.push_back(sec.length);
    fixed.push_back(sec.elements);
  }
  return ShareByLength(spec.elements, lengths, fixed);
}

std::vector<int> DistributeElements(const BeamSpec& spec, const BeamProfile& profile) {
  // Without overlaps the intervals are the sections, and the sections' own counts apply.
  if (!profile.HasOverlap()) return DistributeElements(spec);
  std::vector<double> lengths;
  for (const ProfileInterval& in : profile.Intervals()) lengths.push_back(in.length);
  return ShareByLength(spec.elements, lengths, std::vector<int>(lengths.size(), 0));
}

RfeModel RfeModel::Build(const BeamSpec& spec) {
  Validate(spec);
  RfeModel model;
  model.spec_ = spec;
  model.length_ = spec.Length();
  model.profile_ = BeamProfile::Of(spec);
  model.interval_elements_ = DistributeElements(spec, model.profile_);
  model.section_elements_.assign(spec.sections.size(), 0);

  // Primary division: one sde at each segment middle, c = EI / Delta etc., with the summed
  // properties of the profile interval the segment lies in (docs/rfe-model.md sec. 2 and 13).
  const std::vector<ProfileInterval>& intervals = model.profile_.Intervals();
  for (size_t v = 0; v < intervals.size(); ++v) {
    const ProfileInterval& in = intervals[v];
    const int ne = model.interval_elements_[v];
    const double delta = in.length / ne;
    for (int k = 0; k < ne; ++k) {
      SpringDampingElement sde;
      sde.x = in.x_begin + (k + 0.5) * delta;
      sde.segment_length = delta;
      sde.stiffness = in.EI / delta;
      sde.axial_stiffness = in.EA ? *in.EA / delta : 0.0;
      sde.lateral_stiffness = in.EI_lateral ? *in.EI_lateral / delta : 0.0;
      sde.torsional_stiffness = in.GJ ? *in.GJ / delta : 0.0;
      sde.section = in.first_section;
      sde.interval = static_cast<int>(v);
      model.sdes_.push_back(sde);
    }
    for (int s = in.first_section; s <= in.last_section; ++s) model.section_elements_[s] += ne;
  }
  const int n = model.ElementCount();

  // Secondary division: rfe 0 = [0, x_1], rfe i = [x_i, x_{i+1}], rfe n = [x_n, L]
  // (docs/rfe-model.md sec. 1); mass, centroid and centroidal inertia integrate every section
  // piece on the rfe (sec. 3).
  model.rfes_.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double a = i == 0 ? 0.0 : model.sdes_[i - 1].x;
    const double b = i == n ? model.length_ : model.sdes_[i].x;
    Moments mo = Integrate(model.profile_, a, b);
    double point_inertia = 0.0;
    for (const PointMass& pm : spec.point_masses) {
      // A point mass at an sde belongs to the distal rfe; the tip belongs to rfe n.
      const bool on = pm.position >= a && (pm.position < b || (i == n && pm.position <= b));
      if (!on) continue;
      const double r = pm.position - a;
      mo.m += pm.mass;
      mo.s += pm.mass * r;
      mo.j += pm.mass * r * r;
      point_inertia += pm.inertia;
    }
    RigidElement& rfe = model.rfes_[i];
    rfe.x_begin = a;
    rfe.length = b - a;
    rfe.mass = mo.m;
    rfe.centroid = mo.m > 0.0 ? mo.s / mo.m : 0.5 * (b - a);
    // Parallel-axis theorem about the centroid; clamp the round-off of a point-like rfe.
    rfe.inertia = std::max(0.0, mo.j - mo.m * rfe.centroid * rfe.centroid) + point_inertia;
  }
  // M must be positive definite: something must move with the last sde.
  if (!(model.rfes_[n].mass > 0.0 || model.rfes_[n].inertia > 0.0)) {
    throw std::invalid_argument(
        "boom: the tip rfe [" + Num(model.rfes_[n].x_begin) + ", " + Num(model.length_) +
        "] m has no mass (mass_per_length of the last section and point masses are all 0)");
  }

  // Damping d_k = beta c_k (docs/rfe-model.md sec. 2): beta given, or beta = 2 zeta_1 / omega_1;
  // the modal and Rayleigh models add alpha M + W diag(delta) W^T (sec. 12, rfe/damping_model.h).
  if (spec.damping_model == DampingModel::kStiffness) {
    if (spec.sde_damping_time) {
      model.beta_ = *spec.sde_damping_time;
    } else if (spec.damping_ratio) {
      model.beta_ = 2.0 * *spec.damping_ratio / model.FirstClampedFrequency();
    }
    model.damping_terms_.beta = model.beta_;
  } else {
    // O(n) above kClampedDenseThreshold sdes (rfe/clamped_modes.h): M is never formed.
    model.damping_terms_ = BuildDampingTerms(spec, model, 0.0);
    model.beta_ = model.damping_terms_.beta;
  }
  for (SpringDampingElement& sde : model.sdes_) {
    sde.damping = model.beta_ * sde.stiffness;
    sde.axial_damping = model.beta_ * sde.axial_stiffness;
    sde.lateral_damping = model.beta_ * sde.lateral_stiffness;
    sde.torsional_damping = model.beta_ * sde.torsional_stiffness;
  }
  return model;
}

double RfeModel::TotalMass() const {
  double m = 0.0;
  for (const RigidElement& r : rfes_) m += r.mass;
  return m;
}

double RfeModel::FirstMoment() const {
  double s = 0.0;
  for (const RigidElement& r : rfes_) s += r.mass * (r.x_begin + r.centroid);
  return s;
}

double RfeModel::FootInertia() const {
  double j = 0.0;
  for (const RigidElement& r : rfes_) {
    const double xc = r.x_begin + r.centroid;
    j += r.mass * xc * xc + r.inertia;
  }
  return j;
}

bool RfeModel::HasAxial() const {
  for (const BeamSection& s : spec_.sections) {
    if (!s.EA) return false;
  }
  return true;
}

namespace {

// Composite quantities of the subtree of rfes i..n about the proximal joint x_i of rfe i:
// C_i = sum m, S_i = sum m (x_C - x_i), J_i = sum [m (x_C - x_i)^2 + I_C]; by the backward
// recursion that shifts the reference point (no cancellation of large terms).
struct Composite {
  std::vector<double> c, s, j;
};

Composite Composites(const std::vector<RigidElement>& rfes) {
  const size_t nr = rfes.size();
  Composite co{std::vector<double>(nr + 1, 0.0), std::vector<double>(nr + 1, 0.0),
               std::vector<double>(nr + 1, 0.0)};
  for (size_t i = nr; i-- > 0;) {
    const RigidElement& r = rfes[i];
    const double d = r.length;  // distance from x_i to x_{i+1}
    co.c[i] = co.c[i + 1] + r.mass;
    co.s[i] = co.s[i + 1] + d * co.c[i + 1] + r.mass * r.centroid;
    co.j[i] = co.j[i + 1] + 2.0 * d * co.s[i + 1] + d * d * co.c[i + 1] +
              r.mass * r.centroid * r.centroid + r.inertia;
  }
  return co;
}

}  // namespace

Eigen::MatrixXd RfeModel::MassMatrix() const {
  // M_jk = sum_{i>=k} [m_i (x_Ci - x_j)(x_Ci - x_k) + I_Ci] = J_k + (x_k - x_j) S_k, k = max(j,k).
  const int n = ElementCount();
  const Composite co = Composites(rfes_);
  Eigen::MatrixXd m(n, n);
  for (int k = 1; k <= n; ++k) {
    for (int j = 1; j <= k; ++j) {
      const double v = co.j[k] + (sdes_[k - 1].x - sdes_[j - 1].x) * co.s[k];
      m(j - 1, k - 1) = v;
      m(k - 1, j - 1) = v;
    }
  }
  return m;
}

Eigen::MatrixXd RfeModel::StiffnessMatrix() const {
  Eigen::VectorXd c(ElementCount());
  for (int k = 0; k < ElementCount(); ++k) c[k] = sdes_[k].stiffness;
  return c.asDiagonal();
}

Eigen::MatrixXd RfeModel::DampingMatrix() const {
  Eigen::VectorXd d(ElementCount());
  for (int k = 0; k < ElementCount(); ++k) d[k] = sdes_[k].damping;
  Eigen::MatrixXd dm = d.asDiagonal();
  if (damping_terms_.alpha != 0.0) dm += damping_terms_.alpha * MassMatrix();
  if (damping_terms_.CorrectedModes() > 0) {
    const Eigen::MatrixXd& w = damping_terms_.mass_modes;
    dm += w * damping_terms_.modal_correction.asDiagonal() * w.transpose();
  }
  return dm;
}

Eigen::SparseMatrix<double> RfeModel::SparseMassMatrix() const {
  return MassMatrix().sparseView();
}

namespace {
Eigen::SparseMatrix<double> Diagonal(const Eigen::MatrixXd& dense) {
  const int n = static_cast<int>(dense.rows());
  Eigen::SparseMatrix<double> s(n, n);
  s.reserve(Eigen::VectorXi::Constant(n, 1));
  for (int k = 0; k < n; ++k) s.insert(k, k) = dense(k, k);
  s.makeCompressed();
  return s;
}
}  // namespace

Eigen::SparseMatrix<double> RfeModel::SparseStiffnessMatrix() const {
  return Diagonal(StiffnessMatrix());
}

Eigen::SparseMatrix<double> RfeModel::SparseDampingMatrix() const {
  if (damping_terms_.HasNonDiagonalPart()) return DampingMatrix().sparseView();
  return Diagonal(DampingMatrix());
}

void RfeModel::ApplyMass(const Eigen::Ref<const Eigen::VectorXd>& x,
                         Eigen::Ref<Eigen::VectorXd> y) const {
  // Forward: rotation theta_i of rfe i (stored in y) and transverse displacement w of its joints
  // (rfe 0 is clamped: w_1 = 0, theta_0 = 0). Backward: with F_i = m_i w_Ci, N_i = I_Ci theta_i,
  // y_i = n_i = n_{i+1} + lambda_i f_{i+1} + a_i F_i + N_i, f_i = f_{i+1} + F_i (the moments about
  // sde i of the inertia forces of rfes i..n), recovering w_i = w_{i+1} - theta_i lambda_i.
  const int n = ElementCount();
  double theta = 0.0;
  double w = 0.0;
  for (int i = 1; i <= n; ++i) {
    theta += x[i - 1];
    y[i - 1] = theta;
    w += theta * rfes_[i].length;
  }
  double f = 0.0;
  double mom = 0.0;
  for (int i = n; i >= 1; --i) {
    const RigidElement& r = rfes_[i];
    const double th = y[i - 1];
    w -= th * r.length;
    const double force = r.mass * (w + th * r.centroid);
    mom += r.length * f + r.centroid * force + r.inertia * th;
    f += force;
    y[i - 1] = mom;
  }
}

Eigen::VectorXd RfeModel::RotationCoupling() const {
  // M0_j = sum_{i>=j} [m_i x_Ci (x_Ci - x_j) + I_Ci] = J_j + x_j S_j.
  const int n = ElementCount();
  const Composite co = Composites(rfes_);
  Eigen::VectorXd m0(n);
  for (int j = 1; j <= n; ++j) m0[j - 1] = co.j[j] + sdes_[j - 1].x * co.s[j];
  return m0;
}

Eigen::VectorXd RfeModel::GravityCoupling() const {
  const int n = ElementCount();
  const Composite co = Composites(rfes_);
  Eigen::VectorXd d1(n);
  for (int j = 1; j <= n; ++j) d1[j - 1] = co.s[j];
  return d1;
}

Eigen::VectorXd RfeModel::TransverseInfluence(double x) const {
  const int n = ElementCount();
  Eigen::VectorXd t(n);
  for (int j = 0; j < n; ++j) t[j] = std::max(0.0, x - sdes_[j].x);
  return t;
}

int RfeModel::RfeIndexAt(double x) const {
  if (!(x >= 0.0 && x <= length_)) {
    throw std::invalid_argument("axial position must be in [0, L = " + Num(length_) + "] m, got " +
                                Num(x));
  }
  // Number of sdes at or before x = index of the rfe (sde k at x belongs to rfe k).
  const auto it = std::upper_bound(sdes_.begin(), sdes_.end(), x,
                                   [](double v, const SpringDampingElement& s) { return v < s.x; });
  return static_cast<int>(it - sdes_.begin());
}

double RfeModel::FirstClampedFrequency() const {
  // Largest eigenvalue mu_1 = 1/omega_1^2 of A = K^-1/2 M K^-1/2 by power iteration.
  const int n = ElementCount();
  Eigen::VectorXd k_isqrt(n);
  for (int j = 0; j < n; ++j) k_isqrt[j] = 1.0 / std::sqrt(sdes_[j].stiffness);
  // Start from the static tip-load shape (close to mode 1): u = K^1/2 K^-1 t.
  Eigen::VectorXd u = TransverseInfluence(length_).cwiseProduct(k_isqrt);
  Eigen::VectorXd x(n), y(n);
  double mu = 0.0;
  constexpr int kMaxIterations = 10000;
  constexpr double kRelativeTolerance = 1e-14;  // just above the round-off of the quotient
  for (int it = 0; it < kMaxIterations; ++it) {
    u.normalize();
    x = u.cwiseProduct(k_isqrt);
    ApplyMass(x, y);
    y = y.cwiseProduct(k_isqrt);
    const double mu_new = u.dot(y);
    u = y;
    if (std::abs(mu_new - mu) <= kRelativeTolerance * mu_new) {
      mu = mu_new;
      break;
    }
    mu = mu_new;
  }
  return 1.0 / std::sqrt(mu);
}

Eigen::MatrixXd RfeModel::AxialMassMatrix() const {
  if (!HasAxial()) throw std::logic_error("RfeModel::AxialMassMatrix: the beam has no EA");
  const int n = ElementCount();
  const Composite co = Composites(rfes_);
  Eigen::MatrixXd m(n, n);
  for (int j = 1; j <= n; ++j) {
    for (int k = 1; k <= n; ++k) m(j - 1, k - 1) = co.c[std::max(j, k)];
  }
  return m;
}

Eigen::MatrixXd RfeModel::AxialStiffnessMatrix() const {
  if (!HasAxial()) throw std::logic_error("RfeModel::AxialStiffnessMatrix: the beam has no EA");
  Eigen::VectorXd c(ElementCount());
  for (int k = 0; k < ElementCount(); ++k) c[k] = sdes_[k].axial_stiffness;
  return c.asDiagonal();
}

}  // namespace rfekit::rfe

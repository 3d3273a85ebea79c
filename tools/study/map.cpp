#include "tools/study/map.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace rfekit::study {
namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string Number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

}  // namespace

MapAxis MakeMapAxis(std::string key, std::vector<double> values) {
  MapAxis a;
  a.periodic = EndsWith(key, "phase");
  a.period = a.periodic ? kPhasePeriodDegrees : 0.0;
  a.key = std::move(key);
  a.values = std::move(values);
  return a;
}

bool MapGrid::IsValid(std::string* error) const {
  std::string e;
  if (axes.empty()) e = "a map needs at least one axis";
  for (size_t i = 0; i < axes.size() && e.empty(); ++i) {
    const MapAxis& a = axes[i];
    for (size_t j = 0; j < i; ++j) {
      if (axes[j].key == a.key) e = "axis " + a.key + " is given twice";
    }
    if (!e.empty()) break;
    if (a.values.empty()) {
      e = "axis " + a.key + " has no values";
      break;
    }
    for (size_t k = 0; k < a.values.size() && e.empty(); ++k) {
      if (!std::isfinite(a.values[k])) {
        e = "axis " + a.key + ": value " + Number(a.values[k]) + " is not finite";
      } else if (k > 0 && !(a.values[k] > a.values[k - 1])) {
        e = "axis " + a.key + ": values must be strictly increasing, got " +
            Number(a.values[k - 1]) + " then " + Number(a.values[k]);
      }
    }
    if (e.empty() && a.periodic && !(a.values.back() - a.values.front() < a.period)) {
      e = "axis " + a.key + " is periodic (period " + Number(a.period) +
          "): its values must span less than one period, got " + Number(a.values.front()) +
          " to " + Number(a.values.back());
    }
  }
  if (e.empty() && NodeCount() > (std::int64_t{1} << 31)) e = "the grid has too many nodes";
  if (error != nullptr) *error = e;
  return e.empty();
}

std::int64_t MapGrid::NodeCount() const {
  std::int64_t n = axes.empty() ? 0 : 1;
  for (const auto& a : axes) n *= static_cast<std::int64_t>(a.values.size());
  return n;
}

std::vector<int> MapGrid::Shape() const {
  std::vector<int> s;
  for (const auto& a : axes) s.push_back(static_cast<int>(a.values.size()));
  return s;
}

std::vector<int> MapGrid::Index(std::int64_t node) const {
  std::vector<int> index(axes.size());
  for (size_t i = axes.size(); i-- > 0;) {
    const auto n = static_cast<std::int64_t>(axes[i].values.size());
    index[i] = static_cast<int>(node % n);
    node /= n;
  }
  return index;
}

std::vector<double> MapGrid::Point(std::int64_t node) const {
  const std::vector<int> index = Index(node);
  std::vector<double> p(axes.size());
  for (size_t i = 0; i < axes.size(); ++i) p[i] = axes[i].values[index[i]];
  return p;
}

std::int64_t MapGrid::NodeOf(const std::vector<int>& index) const {
  std::int64_t node = 0;
  for (size_t i = 0; i < axes.size(); ++i) {
    node = node * static_cast<std::int64_t>(axes[i].values.size()) + index[i];
  }
  return node;
}

std::vector<std::int64_t> NodesOfRank(std::int64_t node_count, int rank, int ranks) {
  std::vector<std::int64_t> nodes;
  for (std::int64_t n = rank; n < node_count; n += ranks) nodes.push_back(n);
  return nodes;
}

bool MapDecisionLayout::SameNodes(const MapDecisionLayout& o, std::string* difference) const {
  // Node times are computed from the same model-file values by the same code: equal to round-off.
  constexpr double kTimeTolerance = 1e-12;  // s
  std::string d;
  if (kind != o.kind || variant != o.variant) {
    d = "crane kind/variant " + kind + "/" + variant + " against " + o.kind + "/" + o.variant;
  } else if (channel_names != o.channel_names) {
    d = "other drive channels";
  } else if (time.size() != o.time.size()) {
    d = std::to_string(time.size()) + " nodal values against " + std::to_string(o.time.size());
  } else {
    for (size_t i = 0; i < time.size() && d.empty(); ++i) {
      if (channel_of[i] != o.channel_of[i] || std::abs(time[i] - o.time[i]) > kTimeTolerance) {
        d = "nodal value " + std::to_string(i) + " at t = " + Number(time[i]) + " s against " +
            Number(o.time[i]) + " s";
      }
    }
  }
  if (difference != nullptr) *difference = d;
  return d.empty();
}

MapDecisionLayout DecisionLayoutOf(std::string_view kind, const std::string& variant,
                                   const optim::DriveParameterisation& p,
                                   const crane::Criteria& criteria) {
  MapDecisionLayout l;
  l.kind = std::string(kind);
  l.variant = variant;
  for (int k = 0; k < p.ChannelCount(); ++k) {
    const auto& ch = p.channel(k);
    l.channel_names.push_back(ch.name);
    l.channel_units.push_back(ch.unit);
    const Eigen::VectorXd t = ch.layout->NodeTimes();
    for (int i = 0; i < ch.layout->DecisionSize(); ++i) {
      l.channel_of.push_back(k);
      l.time.push_back(t[ch.layout->NodeOfDecision(i)]);
    }
  }
  for (const auto& spec : criteria.constraints) {
    l.constraint_names.push_back(spec.name);
    l.constraint_units.push_back(spec.unit);
  }
  l.objective_name = criteria.objective_name;
  return l;
}

MapNodeResult ComputeMapNode(const crane::CraneDefinition& crane, const StudyOptions& requested,
                             std::int64_t node, MapDecisionLayout* layout) {
  StudyOptions options = requested;
  options.threads = 1;
  options.progress = nullptr;
  const CaseResult c = RunCase(Study{&crane, std::nullopt}, options);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  MapNodeResult r;
  r.node = node;
  r.ok = c.ok;
  r.message = c.message;
  r.wall_seconds = c.wall_seconds;
  const int size = c.parameterisation.FullSize();
  const int constraints = static_cast<int>(c.criteria.constraints.size());
  r.decision = c.optimal.decision.size() == size ? c.optimal.decision
                                                 : Eigen::VectorXd::Constant(size, kNaN);
  r.objective_initial = c.initial.result.objective;
  r.objective_optimal = c.optimal.name.empty() ? kNaN : c.optimal.result.objective;
  r.feasible = !c.optimal.name.empty() && c.optimal.result.ok && c.optimal.result.feasible;
  r.constraint_values = Eigen::VectorXd::Constant(constraints, kNaN);
  r.constraint_limits = Eigen::VectorXd::Constant(constraints, kNaN);
  r.constraint_satisfied.assign(constraints, 0);
  const auto& cv = c.optimal.result.constraints;
  if (static_cast<int>(cv.size()) == constraints) {
    for (int j = 0; j < constraints; ++j) {
      r.constraint_values[j] = cv[j].value;
      r.constraint_limits[j] = cv[j].limit;
      r.constraint_satisfied[j] = cv[j].satisfied ? 1 : 0;
    }
  }
  r.evaluations = c.optimisation.total_evaluations;
  r.verified = options.verify && !c.verification.name.empty();
  r.verification_objective = r.verified ? c.verification.result.objective : kNaN;
  r.relative_difference = r.verified ? c.relative_difference : kNaN;
  r.verification_feasible = r.verified && c.verification.result.ok && c.verification.result.feasible;
  if (layout != nullptr) *layout = DecisionLayoutOf(crane.Kind(), c.variant, c.parameterisation, c.criteria);
  return r;
}

std::int64_t ComputeMapNodes(const MapGrid& grid, const MapCraneFactory& factory,
                             const StudyOptions& options, const MapBuildOptions& build,
                             const std::vector<std::int64_t>& nodes,
                             const std::function<void(const MapNodeResult&,
                                                      const MapDecisionLayout&)>& on_done) {
  if (build.threads < 1) {
    throw std::invalid_argument("map build: threads must be >= 1, got " +
                                std::to_string(build.threads));
  }
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::int64_t done = 0;
  std::mutex mutex;  // guards done, first_error and on_done
  std::exception_ptr first_error;
  const auto work = [&] {
    while (!stop.load()) {
      const size_t i = next.fetch_add(1);
      if (i >= nodes.size()) return;
      try {
        const std::int64_t node = nodes[i];
        const auto crane = factory(grid.Point(node));
        MapDecisionLayout layout;
        const MapNodeResult r = ComputeMapNode(*crane, options, node, &layout);
        const std::lock_guard<std::mutex> lock(mutex);
        if (first_error) return;
        on_done(r, layout);
        ++done;
        if (build.max_nodes >= 0 && done >= build.max_nodes) stop = true;
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  if (build.max_nodes == 0) return 0;
  const int threads = static_cast<int>(std::min<size_t>(build.threads, std::max<size_t>(nodes.size(), 1)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return done;
}

MapStencil Stencil(const MapGrid& grid, const std::vector<double>& point) {
  if (point.size() != grid.axes.size()) {
    throw std::invalid_argument("a map point needs " + std::to_string(grid.axes.size()) +
                                " values, got " + std::to_string(point.size()));
  }
  // Per axis: up to two (index, weight) pairs.
  std::vector<std::vector<std::pair<int, double>>> per_axis(grid.axes.size());
  MapStencil s;
  s.point = point;
  for (size_t i = 0; i < grid.axes.size(); ++i) {
    const MapAxis& a = grid.axes[i];
    const std::vector<double>& v = a.values;
    const int n = static_cast<int>(v.size());
    double x = point[i];
    if (!std::isfinite(x)) {
      throw std::out_of_range("axis " + a.key + ": the value " + Number(x) + " is not finite");
    }
    if (a.periodic) {
      x = v.front() + std::fmod(x - v.front(), a.period);
      if (x < v.front()) x += a.period;
      if (x >= v.front() + a.period) x -= a.period;  // round-off of fmod
      s.point[i] = x;
    }
    const auto range = [&] {
      return a.periodic ? " (periodic, period " + Number(a.period) + ")"
                        : ": the grid spans [" + Number(v.front()) + ", " + Number(v.back()) + "]";
    };
    if (n == 1) {
      if (x != v.front()) {
        throw std::out_of_range("axis " + a.key + ": " + Number(point[i]) +
                                " is outside the map, which has the single value " +
                                Number(v.front()) + range());
      }
      per_axis[i] = {{0, 1.0}};
      continue;
    }
    if (!a.periodic && (x < v.front() || x > v.back())) {
      throw std::out_of_range("axis " + a.key + ": " + Number(x) + " is outside the map" + range());
    }
    if (x >= v.back()) {
      if (x == v.back()) {
        per_axis[i] = {{n - 1, 1.0}};
      } else {  // periodic wrap: between the last value and the first one, one period on
        const double w = (x - v.back()) / (v.front() + a.period - v.back());
        per_axis[i] = {{n - 1, 1.0 - w}, {0, w}};
      }
      continue;
    }
    const int k = static_cast<int>(std::upper_bound(v.begin(), v.end(), x) - v.begin()) - 1;
    const double w = (x - v[k]) / (v[k + 1] - v[k]);
    per_axis[i] = {{k, 1.0 - w}, {k + 1, w}};
  }
  // The tensor product of the per-axis pairs; zero weights dropped.
  std::vector<size_t> choice(grid.axes.size(), 0);
  while (true) {
    double weight = 1.0;
    std::vector<int> index(grid.axes.size());
    for (size_t i = 0; i < grid.axes.size(); ++i) {
      index[i] = per_axis[i][choice[i]].first;
      weight *= per_axis[i][choice[i]].second;
    }
    if (weight != 0.0) {
      s.nodes.push_back(grid.NodeOf(index));
      s.weights.push_back(weight);
    }
    size_t i = 0;
    while (i < choice.size() && ++choice[i] == per_axis[i].size()) choice[i++] = 0;
    if (i == choice.size()) break;
  }
  return s;
}

Eigen::VectorXd Interpolate(const MapStencil& stencil, const Eigen::MatrixXd& rows) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(rows.cols());
  for (size_t k = 0; k < stencil.nodes.size(); ++k) {
    if (stencil.weights[k] == 1.0) return rows.row(stencil.nodes[k]).transpose();  // exact at a node
    x += stencil.weights[k] * rows.row(stencil.nodes[k]).transpose();
  }
  return x;
}

std::string HashText(std::string_view text) {
  // FNV-1a, 64 bit (offset basis and prime of the published definition).
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof(out), "%016llx", static_cast<unsigned long long>(h));
  return out;
}

}  // namespace rfekit::study

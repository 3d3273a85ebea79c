#include "optim/multi_start.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <mutex>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "optim/thread_pool.h"

namespace rfekit::optim {
namespace {

double UnitDouble(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform integer in [0, n) by rejection, portable (std::uniform_int_distribution is not).
std::uint64_t UnitIndex(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  for (;;) {
    const std::uint64_t r = rng();
    if (r < limit) return r % n;
  }
}

}  // namespace

bool MultiStartOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (starts < 1) {
    msg << "MultiStartOptions: starts = " << starts << ", must be >= 1";
  } else if (threads < 1) {
    msg << "MultiStartOptions: threads = " << threads << ", must be >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = msg.str();
  return false;
}

std::vector<Eigen::VectorXd> MultiStartPoints(const Problem& problem, const Eigen::VectorXd& x0,
                                              const MultiStartOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  CheckMinimizeInput(problem, x0, "MultiStart");
  const int n = problem.NumVariables();
  const Eigen::VectorXd lower = problem.Lower();
  const Eigen::VectorXd range = problem.Upper() - lower;
  std::vector<Eigen::VectorXd> points(static_cast<std::size_t>(options.starts), Eigen::VectorXd(n));
  points[0] = problem.Project(x0);
  if (options.starts == 1) return points;
  if (options.sampling == StartSampling::kUniform) {
    for (int k = 1; k < options.starts; ++k) {
      std::mt19937_64 rng(options.seed + static_cast<std::uint64_t>(k));
      for (int i = 0; i < n; ++i) points[k][i] = lower[i] + range[i] * UnitDouble(rng);
    }
  } else {
    // Latin hypercube: in each dimension, the K-1 points fall one into each of K-1 equal strata
    // (Fisher-Yates permutation of the strata, uniform jitter inside a stratum).
    const int m = options.starts - 1;
    std::mt19937_64 rng(options.seed);
    std::vector<int> strata(static_cast<std::size_t>(m));
    for (int i = 0; i < n; ++i) {
      std::iota(strata.begin(), strata.end(), 0);
      for (int j = m - 1; j > 0; --j) {
        std::swap(strata[j], strata[UnitIndex(rng, static_cast<std::uint64_t>(j) + 1)]);
      }
      for (int j = 0; j < m; ++j) {
        const double u = (strata[j] + UnitDouble(rng)) / m;
        points[j + 1][i] = std::min(lower[i] + range[i] * u, lower[i] + range[i]);
      }
    }
  }
  return points;
}

bool IsBetterRun(const Summary& a, const Summary& b) {
  if (a.has_solution != b.has_solution) return a.has_solution;
  if (!a.has_solution) return false;
  if (a.feasible != b.feasible) return a.feasible;
  return a.feasible ? a.best_value < b.best_value : a.best_merit < b.best_merit;
}

void MultiStart(const Problem& problem, const Minimizer& minimizer, const Eigen::VectorXd& x0,
                const MultiStartOptions& options, MultiStartSummary* summary, const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  *summary = MultiStartSummary{};
  summary->start_points = MultiStartPoints(problem, x0, options);
  const int k_starts = options.starts;
  summary->runs.assign(static_cast<std::size_t>(k_starts), Summary{});
  std::mutex progress_mutex;
  ProgressCallback serialised;
  if (progress) {
    serialised = [&](const Progress& p) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(p);
    };
  }
  // One evaluator per pool thread, made before any run starts; each run evaluates sequentially on
  // the evaluator of the thread that runs it.
  const int threads = std::min(options.threads, k_starts);
  EvaluatorPool evaluators(problem, threads);
  ThreadPool pool(threads);
  pool.ParallelFor(k_starts, [&](int k, int worker) {
    RunControl control;
    control.evaluators = &evaluators;
    control.worker = worker;
    control.start_index = k;
    control.allow_threads = false;
    control.progress = serialised;
    minimizer.Minimize(problem, summary->start_points[k], control, &summary->runs[k]);
  });
  int best = 0;
  for (int k = 0; k < k_starts; ++k) {
    summary->total_evaluations += summary->runs[k].evaluations;
    if (IsBetterRun(summary->runs[k], summary->runs[best])) best = k;
  }
  summary->best_start = best;
  summary->best = summary->runs[best];
  summary->wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace rfekit::optim

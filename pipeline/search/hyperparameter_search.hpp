// Derivative-free hyperparameter search with NLopt (Johnson, "The NLopt nonlinear-optimization
// package"), generic over an objective: parameters live in a normalised box [0, 1]^d, log10
// parameters in log space, integer parameters are rounded before evaluation and repeated points
// are answered from a cache.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gnssguard {

/// One searched quantity, for example {"learning_rate", 1e-4, 1e-1, false, true}.
struct SearchParameter {
  std::string name;
  double lower = 0.0;
  double upper = 1.0;
  bool integer = false;      ///< rounded to the nearest integer before evaluation
  bool log10_scale = false;  ///< searched uniformly in log10 (needs lower > 0)
};

struct SearchOptions {
  /// Any derivative-free NLopt algorithm by its NLopt name: LN_* (local) or GN_* (global).
  /// GN_MLSL and GN_MLSL_LDS run LN_SBPLX as their local optimiser.
  std::string algorithm = "LN_SBPLX";
  /// Budget of fresh objective evaluations. Cache hits are recorded as trials (from_cache) but do
  /// not count; NLopt itself may propose at most 10 * max_trials + 100 points in all.
  int max_trials = 30;
  double max_seconds = 0.0;  ///< wall-time budget; 0 means none. No trial starts after it runs out.
  /// Seeds NLopt's random generator (nlopt_srand) before the run, for GN_* and LN_PRAXIS.
  /// nlopt_srand sets process-global state: do not run two searches concurrently.
  std::uint64_t seed = 0;
  std::vector<double> initial;  ///< optional start, in parameter units; default the box centre

  /// ConfigError naming "search.<key>" when a value is out of range or does not fit `parameters`.
  void validate(const std::vector<SearchParameter>& parameters) const;
};

/// One evaluation (or cache answer) in the order NLopt asked for it.
struct Trial {
  std::vector<double> values;  ///< in parameter units, integers already rounded
  double objective = 0.0;
  double seconds = 0.0;  ///< wall time of the objective call; 0 for a cache hit
  bool from_cache = false;
};

struct SearchResult {
  std::vector<Trial> trials;
  std::size_t best_trial = 0;  ///< index into trials of the lowest finite objective
  /// NLopt's result name ("XTOL_REACHED", ...), or "MAXEVAL_REACHED" / "MAXTIME_REACHED" when the
  /// trial or time budget stopped the search.
  std::string nlopt_result;
  int evaluations = 0;  ///< fresh objective calls (trials not from the cache)
};

/// The derivative-free algorithms this NLopt build offers, by name.
std::vector<std::string> derivative_free_algorithms();

/// Minimises `objective` over the box of `parameters`. `on_trial`, when set, sees the result so
/// far after every trial. An exception from the objective stops the search and is rethrown; a
/// non-finite objective is recorded and reported to NLopt as +HUGE_VAL. Throws NumericError when
/// no trial gave a finite objective.
SearchResult minimise(const std::vector<SearchParameter>& parameters, const SearchOptions& options,
                      const std::function<double(const std::vector<double>&)>& objective,
                      const std::function<void(const SearchResult&)>& on_trial = {});

}  // namespace gnssguard

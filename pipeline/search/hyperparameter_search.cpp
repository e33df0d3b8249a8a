// NLopt-driven minimisation in a normalised box with integer rounding, a point cache and budgets.
#include "search/hyperparameter_search.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <type_traits>

#include "core/error.hpp"

namespace gnssguard {
namespace {

bool is_derivative_free(const std::string& name) {
  return name.rfind("LN_", 0) == 0 || name.rfind("GN_", 0) == 0;
}

bool needs_sub_algorithm(const std::string& name) { return name.find("AUGLAG") != std::string::npos; }

nlopt_algorithm algorithm_from_name(const std::string& name) {
  const std::vector<std::string> valid = derivative_free_algorithms();
  // Looked up among NLopt's names rather than with nlopt_algorithm_from_string, which returns -1
  // for an unknown name: no value of the enum, undefined behaviour once held in one (fuzz_manifest).
  bool known = false;
  for (int i = 0; i < NLOPT_NUM_ALGORITHMS; ++i) {
    if (name != nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(i))) continue;
    known = true;
    if (std::find(valid.begin(), valid.end(), name) != valid.end()) return static_cast<nlopt_algorithm>(i);
  }
  throw ConfigError("", "search.algorithm",
                    fmt::format("{} algorithm \"{}\"; expected one of {}",
                                known ? "not a derivative-free" : "unknown", name, fmt::join(valid, ", ")));
}

double to_value(const SearchParameter& p, double unit) {
  unit = std::clamp(unit, 0.0, 1.0);  // LN_NEWUOA and LN_PRAXIS may step outside the box
  double value =
      p.log10_scale ? std::pow(10.0, std::log10(p.lower) + unit * (std::log10(p.upper) - std::log10(p.lower)))
                    : p.lower + unit * (p.upper - p.lower);
  if (p.integer) value = std::round(value);
  return std::clamp(value, p.lower, p.upper);
}

double to_unit(const SearchParameter& p, double value) {
  if (p.upper == p.lower) return 0.5;
  return p.log10_scale
             ? (std::log10(value) - std::log10(p.lower)) / (std::log10(p.upper) - std::log10(p.lower))
             : (value - p.lower) / (p.upper - p.lower);
}

enum class StopReason { kNone, kTrials, kTime, kObjectiveThrew };

struct SearchState {
  const std::vector<SearchParameter>* parameters;
  const SearchOptions* options;
  const std::function<double(const std::vector<double>&)>* objective;
  const std::function<void(const SearchResult&)>* on_trial;
  nlopt_opt opt;
  std::chrono::steady_clock::time_point start;
  std::map<std::vector<double>, double> cache;
  SearchResult result;
  StopReason stop = StopReason::kNone;
  std::exception_ptr error;
};

double elapsed_s(const SearchState& state) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - state.start).count();
}

void record(SearchState& state, Trial trial) {
  state.result.trials.push_back(std::move(trial));
  const std::size_t index = state.result.trials.size() - 1;
  const double value = state.result.trials[index].objective;
  const double best = state.result.trials[state.result.best_trial].objective;
  if (std::isfinite(value) && (!std::isfinite(best) || value < best || index == 0))
    state.result.best_trial = index;
  if (*state.on_trial) (*state.on_trial)(state.result);
}

// NLopt callback: C code sits between us and nlopt_optimize, so nothing may throw through it.
double evaluate(unsigned dimension, const double* unit, double* /*gradient*/, void* data) {
  auto& state = *static_cast<SearchState*>(data);
  try {
    std::vector<double> values(dimension);
    for (unsigned k = 0; k < dimension; ++k) values[k] = to_value((*state.parameters)[k], unit[k]);
    if (const auto hit = state.cache.find(values); hit != state.cache.end()) {
      record(state, Trial{values, hit->second, 0.0, true});
    } else {
      const bool out_of_time =
          state.options->max_seconds > 0.0 && elapsed_s(state) >= state.options->max_seconds;
      if (state.result.evaluations >= state.options->max_trials || out_of_time) {
        state.stop = out_of_time ? StopReason::kTime : StopReason::kTrials;
        nlopt_force_stop(state.opt);
        return HUGE_VAL;
      }
      const auto begin = std::chrono::steady_clock::now();
      const double value = (*state.objective)(values);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      ++state.result.evaluations;
      state.cache.emplace(values, value);
      record(state, Trial{values, value, seconds, false});
    }
    const double value = state.result.trials.back().objective;
    return std::isfinite(value) ? value : HUGE_VAL;
  } catch (...) {
    state.error = std::current_exception();
    state.stop = StopReason::kObjectiveThrew;
    nlopt_force_stop(state.opt);
    return HUGE_VAL;
  }
}

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};

}  // namespace

std::vector<std::string> derivative_free_algorithms() {
  std::vector<std::string> names;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const auto algorithm = static_cast<nlopt_algorithm>(a);
    const std::string name = nlopt_algorithm_to_string(algorithm);
    const std::string description = nlopt_algorithm_name(algorithm);
    if (is_derivative_free(name) && !needs_sub_algorithm(name) &&
        description.find("NOT COMPILED") == std::string::npos) {
      names.push_back(name);
    }
  }
  return names;
}

void SearchOptions::validate(const std::vector<SearchParameter>& parameters) const {
  algorithm_from_name(algorithm);
  if (parameters.empty()) throw ConfigError("", "search.parameters", "must list at least one parameter");
  if (max_trials < 1)
    throw ConfigError("", "search.max_trials", fmt::format("must be >= 1, got {}", max_trials));
  if (!(max_seconds >= 0.0))
    throw ConfigError("", "search.max_seconds", fmt::format("must be >= 0, got {}", max_seconds));
  for (const SearchParameter& p : parameters) {
    const std::string key = "search.parameters." + p.name;
    if (!(p.lower <= p.upper) || !std::isfinite(p.lower) || !std::isfinite(p.upper)) {
      throw ConfigError("", key,
                        fmt::format("expected finite lower <= upper, got [{}, {}]", p.lower, p.upper));
    }
    if (p.log10_scale && !(p.lower > 0.0)) {
      throw ConfigError("", key, fmt::format("log10 scale needs lower > 0, got {}", p.lower));
    }
  }
  if (!initial.empty()) {
    if (initial.size() != parameters.size()) {
      throw ConfigError(
          "", "search.initial",
          fmt::format("expected {} values (one per parameter), got {}", parameters.size(), initial.size()));
    }
    for (std::size_t k = 0; k < initial.size(); ++k) {
      if (!(initial[k] >= parameters[k].lower && initial[k] <= parameters[k].upper)) {
        throw ConfigError("", "search.initial",
                          fmt::format("{} = {} is outside [{}, {}]", parameters[k].name, initial[k],
                                      parameters[k].lower, parameters[k].upper));
      }
    }
  }
}

SearchResult minimise(const std::vector<SearchParameter>& parameters, const SearchOptions& options,
                      const std::function<double(const std::vector<double>&)>& objective,
                      const std::function<void(const SearchResult&)>& on_trial) {
  options.validate(parameters);
  const nlopt_algorithm algorithm = algorithm_from_name(options.algorithm);
  const auto dimension = static_cast<unsigned>(parameters.size());
  const std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter> opt(nlopt_create(algorithm, dimension));
  std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter> local;
  if (options.algorithm.rfind("GN_MLSL", 0) == 0) {
    local.reset(nlopt_create(NLOPT_LN_SBPLX, dimension));
    nlopt_set_local_optimizer(opt.get(), local.get());
  }
  SearchState state{
      &parameters, &options, &objective,        &on_trial, opt.get(), std::chrono::steady_clock::now(),
      {},          {},       StopReason::kNone, nullptr};
  nlopt_srand(static_cast<unsigned long>(options.seed));
  nlopt_set_lower_bounds1(opt.get(), 0.0);
  nlopt_set_upper_bounds1(opt.get(), 1.0);
  nlopt_set_min_objective(opt.get(), evaluate, &state);
  nlopt_set_maxeval(opt.get(), 10 * options.max_trials + 100);
  if (options.max_seconds > 0.0) nlopt_set_maxtime(opt.get(), options.max_seconds);
  nlopt_set_xtol_abs1(opt.get(), 1e-4);  // a ten-thousandth of each range: finer is noise for hyperparameters
  std::vector<double> unit(dimension, 0.5);
  for (std::size_t k = 0; k < options.initial.size(); ++k)
    unit[k] = to_unit(parameters[k], options.initial[k]);
  double best_unit_value = 0.0;
  const nlopt_result code = nlopt_optimize(opt.get(), unit.data(), &best_unit_value);
  if (state.error) std::rethrow_exception(state.error);
  SearchResult result = std::move(state.result);
  if (state.stop == StopReason::kTrials) {
    result.nlopt_result = "MAXEVAL_REACHED";
  } else if (state.stop == StopReason::kTime) {
    result.nlopt_result = "MAXTIME_REACHED";
  } else {
    result.nlopt_result = nlopt_result_to_string(code);
  }
  if (result.trials.empty() || !std::isfinite(result.trials[result.best_trial].objective)) {
    throw NumericError("", "search", fmt::format("no finite objective in {} trials", result.trials.size()));
  }
  return result;
}

}  // namespace gnssguard

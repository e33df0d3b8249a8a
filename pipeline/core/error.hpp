// The error hierarchy of gnssguard: every failure a user can cause names the file, the dataset or
// manifest key, and what is wrong (expected versus actual). Stages turn it into one line at main.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace gnssguard {

/// Base of every error gnssguard raises on purpose. `what()` is the one line shown to the user:
/// "<file>: <dataset or key>: <reason>", leaving out the parts that are empty.
class Error : public std::runtime_error {
 public:
  Error(std::string file, std::string dataset, std::string reason);

  const std::string& file() const { return file_; }
  const std::string& dataset() const { return dataset_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string dataset_;
  std::string reason_;
};

/// A manifest or command-line setting is missing, unknown, of the wrong type or out of range.
/// `dataset` holds the manifest key (for example "label.train_count" or "label.train_count (line 12)").
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// An input file or dataset is missing, malformed, or inconsistent with the others.
class DataError : public Error {
 public:
  using Error::Error;
};

/// A computation produced NaN/Inf or failed to converge where it must not.
class NumericError : public Error {
 public:
  using Error::Error;
};

/// Runs `work` on data read from `file`. An Error it throws that names no file (a computation that
/// does not know where its data came from) is thrown again, of the same type, naming `file`, so that
/// the one line a user sees always says which file to look at.
template <typename Work>
decltype(auto) naming_file(const std::string& file, Work&& work) {
  try {
    return std::forward<Work>(work)();
  } catch (const ConfigError& error) {
    if (!error.file().empty()) throw;
    throw ConfigError(file, error.dataset(), error.reason());
  } catch (const DataError& error) {
    if (!error.file().empty()) throw;
    throw DataError(file, error.dataset(), error.reason());
  } catch (const NumericError& error) {
    if (!error.file().empty()) throw;
    throw NumericError(file, error.dataset(), error.reason());
  }
}

}  // namespace gnssguard

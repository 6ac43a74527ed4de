// The config argument of the Python module's functions: a path of a text-format RunConfig or
// the config's text itself, and how a truav::Status becomes a Python exception.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <utility>
#include <vector>

#include "common/status.h"
#include "truav/config.pb.h"

namespace truav::python {

// `config` names an existing file: LoadRunConfig (the base chain resolved against it). Otherwise
// it is text when it holds a '{', ':' or a newline (ParseRunConfig, named "<config text>"; a
// `base` is refused there), and else a missing file (kNotFound, naming it). `required` as for
// LoadRunConfig. Errors name the file, line, column and field where known.
StatusOr<config::RunConfig> LoadConfigArg(const std::string& config,
                                          const std::vector<std::string>& required = {"sim"});

// Whether LoadConfigArg reads `config` as text rather than as a path.
bool IsConfigText(const std::string& config);

// Throws the Python exception for a failed status: FileNotFoundError for kNotFound, ValueError
// for every other code. `where` prefixes the message ("VectorEnv: ...").
[[noreturn]] void ThrowStatus(const Status& status, const std::string& where);

// The value, or ThrowStatus.
template <class T>
T ValueOrThrow(StatusOr<T> v, const std::string& where) {
  if (!v.ok()) ThrowStatus(v.status(), where);
  return std::move(v).value();
}

}  // namespace truav::python

namespace truav::python {

// A seed argument: a Python int in [0, 2^64) (not a bool); TypeError or ValueError naming
// `where` otherwise.
uint64_t SeedArg(const pybind11::handle& seed, const std::string& where);

}  // namespace truav::python

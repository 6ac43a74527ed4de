// The parts of the native module _truav, each registered on the module by its own file.
#pragma once

#include <pybind11/pybind11.h>

#include <mutex>
#include <string>

#include "common/policy/policy.h"

namespace truav::python {

// truav.Policy: a policy shared by Python threads. The C++ policy keeps scratch buffers, so
// calls take turns on `mu` (taken with the GIL released).
struct PyPolicy {
  policy::Policy policy;
  std::string path;  // the file it was loaded from
  std::mutex mu;
};

void BindVectorEnv(pybind11::module_& m);  // vector_env.cc: VectorEnv, PidController
void BindPolicy(pybind11::module_& m);     // policy_bindings.cc: Rng, Policy, load_policy
void BindEvaluate(pybind11::module_& m);   // evaluate_bindings.cc: evaluate, check_config

}  // namespace truav::python

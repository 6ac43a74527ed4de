// The native part of the Python package truav (truav/__init__.py documents the package).
#include <pybind11/pybind11.h>
#include <spdlog/spdlog.h>

#include "common/python/bindings.h"
#include "common/sim/batch_env.h"

PYBIND11_MODULE(_truav, m) {
  m.doc() = "truav's simulator, policies and evaluation (the native part of the package truav)";
  // Evaluation logs its progress through spdlog; from Python only warnings and errors show.
  spdlog::set_level(spdlog::level::warn);
  m.attr("OBS_DIM") = static_cast<int>(truav::sim::kObsDim);  // an enumerator of ObsIndex
  m.attr("ACT_DIM") = truav::sim::kActDim;
  m.def(
      "set_log_level",
      [](const std::string& level) {
        const auto l = spdlog::level::from_str(level);
        if (l == spdlog::level::off && level != "off") {
          throw pybind11::value_error("set_log_level: unknown level '" + level +
                                      "' (trace, debug, info, warn, error, critical, off)");
        }
        spdlog::set_level(l);
      },
      pybind11::arg("level"), "The level of truav's C++ log (default warn).");
  truav::python::BindVectorEnv(m);
  truav::python::BindPolicy(m);
  truav::python::BindEvaluate(m);
}

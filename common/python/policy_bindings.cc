// truav.Rng, truav.Policy and truav.load_policy: a trained policy (common/policy/policy.h) from
// Python, with the actions truav-eval (mean) and truav-actor (sample) compute.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <mutex>

#include "common/policy/policy.h"
#include "common/policy/policy_file.h"
#include "common/python/bindings.h"
#include "common/python/config_arg.h"

namespace truav::python {
namespace py = pybind11;

namespace {

// obs as a C-contiguous float64 array of n rows (shape (n, 12), or (12,) for one row, then
// *single is set), every value finite; TypeError or ValueError naming `where` otherwise.
py::array_t<double> ObsArg(const py::object& obs, const std::string& where, bool* single) {
  py::array raw = py::array::ensure(obs);
  if (!raw) {
    throw py::type_error(where + ": obs must be an array of shape (n, 12) (got " +
                         std::string(py::str(py::type::handle_of(obs).attr("__name__"))) + ")");
  }
  if (raw.dtype().kind() != 'f' || (raw.dtype().itemsize() != 8 && raw.dtype().itemsize() != 4)) {
    throw py::type_error(where + ": obs have dtype " + std::string(py::str(raw.dtype())) +
                         ", expected float64 (or float32)");
  }
  *single = raw.ndim() == 1;
  const bool ok = (raw.ndim() == 2 && raw.shape(1) == sim::kObsDim) ||
                  (raw.ndim() == 1 && raw.shape(0) == sim::kObsDim);
  if (!ok) {
    std::string shape;
    for (py::ssize_t d = 0; d < raw.ndim(); ++d) {
      shape += (d ? ", " : "") + std::to_string(raw.shape(d));
    }
    throw py::value_error(where + ": obs have shape (" + shape + "), expected (n, " +
                          std::to_string(sim::kObsDim) + ") or (" + std::to_string(sim::kObsDim) +
                          ",)");
  }
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  const double* p = a.data();
  for (py::ssize_t k = 0; k < a.size(); ++k) {
    if (!std::isfinite(p[k])) {
      throw py::value_error(where + ": obs[" + std::to_string(k / sim::kObsDim) + ", " +
                            std::to_string(k % sim::kObsDim) + "] is not finite (" +
                            std::to_string(p[k]) + ")");
    }
  }
  return a;
}

py::array_t<double> ActionArray(py::ssize_t n, bool single) {
  if (single) return py::array_t<double>(static_cast<py::ssize_t>(sim::kActDim));
  return py::array_t<double>({n, static_cast<py::ssize_t>(sim::kActDim)});
}

}  // namespace

void BindPolicy(py::module_& m) {
  py::class_<random::Rng>(m, "Rng", R"doc(
truav's random generator (xoshiro256**), as the actor uses it to draw actions: Rng(seed).
)doc")
      .def(py::init([](const py::object& seed) {
             return std::make_unique<random::Rng>(SeedArg(seed, "Rng: seed"));
           }),
           py::arg("seed") = 0)
      .def("uniform", &random::Rng::Uniform, "A uniform draw in [0, 1).");

  py::class_<PyPolicy>(m, "Policy", R"doc(
A trained Gaussian policy (load_policy): its network, log-std and frozen observation normaliser.

mean(obs) -> actions: the deterministic actions truav-eval flies (the means, clipped to [-1, 1]).
sample(obs, rng) -> (actions, log_prob): actions drawn as truav-actor draws them (means plus
exp(log_std) times standard normals from rng, a truav.Rng; not clipped, the environment clips)
and their log-densities. obs: float64 (or float32) of shape (n, 12), or (12,) for one
observation (actions then of shape (4,)); every value finite.
)doc")
      .def(
          "mean",
          [](PyPolicy& p, const py::object& obs) {
            bool single = false;
            py::array_t<double> o = ObsArg(obs, "Policy.mean", &single);
            const py::ssize_t n = o.size() / sim::kObsDim;
            py::array_t<double> actions = ActionArray(n, single);
            const double* in = o.data();
            double* out = actions.mutable_data();
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(p.mu);
              p.policy.Mean(in, static_cast<int>(n), out);
            }
            return actions;
          },
          py::arg("obs"))
      .def(
          "sample",
          [](PyPolicy& p, const py::object& obs, random::Rng& rng) {
            bool single = false;
            py::array_t<double> o = ObsArg(obs, "Policy.sample", &single);
            const py::ssize_t n = o.size() / sim::kObsDim;
            py::array_t<double> actions = ActionArray(n, single);
            py::array_t<double> log_prob(n);
            const double* in = o.data();
            double* out = actions.mutable_data();
            double* lp = log_prob.mutable_data();
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(p.mu);
              p.policy.Act(in, static_cast<int>(n), rng, out, lp);
            }
            if (single) return py::make_tuple(actions, py::float_(lp[0]));
            return py::make_tuple(actions, log_prob);
          },
          py::arg("obs"), py::arg("rng"))
      .def_property_readonly("path", [](const PyPolicy& p) { return p.path; })
      .def_property_readonly("version", [](const PyPolicy& p) { return p.policy.version(); })
      .def_property_readonly("log_std",
                             [](const PyPolicy& p) {
                               const auto& s = p.policy.log_std();
                               py::array_t<double> a(static_cast<py::ssize_t>(s.size()));
                               for (size_t k = 0; k < s.size(); ++k) a.mutable_data()[k] = s[k];
                               return a;
                             })
      .def_property_readonly("hidden_sizes", [](const PyPolicy& p) {
        const std::vector<int>& sizes = p.policy.shape().sizes();
        return std::vector<int>(sizes.begin() + 1, sizes.end() - 1);
      });

  m.def(
      "load_policy",
      [](const std::string& path) {
        auto p = std::make_unique<PyPolicy>();
        p->policy = ValueOrThrow(policy::LoadAnyPolicy(path), "load_policy");
        p->path = path;
        return p;
      },
      py::arg("path"), R"doc(
The policy of a policy file (truav.policy: runs/<name>/policy.bin, policies/*.bin) or of a
learner checkpoint (runs/<name>/checkpoint.bin). FileNotFoundError for a file that cannot be
opened, ValueError for one that is damaged, of another kind or of a newer format.
)doc");
}

}  // namespace truav::python

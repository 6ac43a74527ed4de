// truav's evaluation (truav-eval's RunEval, common/eval/cli.h) from Python, of a loaded policy,
// a classical controller by name, or a Python callable obs -> actions.
#include <google/protobuf/util/json_util.h>
#include <pybind11/numpy.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

#include "common/eval/cli.h"
#include "common/policy/policy.h"
#include "common/policy/policy_controller.h"
#include "common/python/bindings.h"
#include "common/python/config_arg.h"

namespace truav::python {
namespace py = pybind11;

namespace {

// A Python callable as a controller: called with the observations (float64, (n, 12)) with the
// GIL held; its result must be finite floating point actions of shape (n, 4). A Python exception
// it raises, or a result of the wrong kind, ends the evaluation with that exception.
class CallableController : public control::Controller {
 public:
  explicit CallableController(py::object fn) : fn_(std::move(fn)) {}
  ~CallableController() override {
    py::gil_scoped_acquire acquire;
    fn_ = py::object();
  }
  std::string name() const override { return "python"; }
  void Reset(int) override {}
  void Act(const sim::BatchEnv& env, double* actions) override {
    py::gil_scoped_acquire acquire;
    const py::ssize_t n = env.num_envs();
    py::array_t<double> obs({n, static_cast<py::ssize_t>(sim::kObsDim)});
    std::memcpy(obs.mutable_data(), env.observations(), sizeof(double) * n * sim::kObsDim);
    py::object result = fn_(obs);
    py::array raw = py::array::ensure(result);
    const std::string where = "evaluate: the controller's actions";
    if (!raw || raw.dtype().kind() != 'f') {
      throw py::type_error(
          where + " must be a floating point array of shape (" + std::to_string(n) + ", 4) (got " +
          (raw ? "dtype " + std::string(py::str(raw.dtype()))
               : std::string(py::str(py::type::handle_of(result).attr("__name__")))) +
          ")");
    }
    if (raw.ndim() != 2 || raw.shape(0) != n || raw.shape(1) != sim::kActDim) {
      std::string shape;
      for (py::ssize_t d = 0; d < raw.ndim(); ++d) {
        shape += (d ? ", " : "") + std::to_string(raw.shape(d));
      }
      throw py::value_error(where + " have shape (" + shape + "), expected (" + std::to_string(n) +
                            ", " + std::to_string(sim::kActDim) + ")");
    }
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
    const double* p = a.data();
    for (py::ssize_t k = 0; k < n * sim::kActDim; ++k) {
      if (!std::isfinite(p[k])) {
        throw py::value_error(where + "[" + std::to_string(k / sim::kActDim) + ", " +
                              std::to_string(k % sim::kActDim) + "] is not finite");
      }
      actions[k] = p[k];
    }
  }

 private:
  py::object fn_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

void BindEvaluate(py::module_& m) {
  m.def(
      "check_config",
      [](const std::string& config) { ValueOrThrow(LoadConfigArg(config, {"sim"}), "config"); },
      py::arg("config"),
      "Raises the error a config (a path or text) would give, or returns None when it loads.");
  m.def(
      "_config_json",
      [](const std::string& config) {
        const config::RunConfig cfg = ValueOrThrow(LoadConfigArg(config, {"sim"}), "config");
        google::protobuf::util::JsonPrintOptions json;
        json.always_print_primitive_fields = true;
        json.preserve_proto_field_names = true;
        std::string text;
        if (auto st = google::protobuf::util::MessageToJsonString(cfg, &text, json); !st.ok()) {
          throw std::runtime_error("config: " + st.ToString());
        }
        return text;
      },
      py::arg("config"));
  m.def("is_config_text", &IsConfigText, py::arg("config"),
        "Whether a config argument is read as text (not as a path).");
  m.def(
      "_evaluate",
      [](const py::object& controller, const std::string& config_path, int episodes,
         const py::object& seed, int batch, const std::string& out) {
        eval::EvalArgs args;
        args.config_path = config_path;
        args.episodes = episodes;
        args.seed = SeedArg(seed, "evaluate: seed");
        args.batch = batch;
        args.out_dir = out;
        args.csv_episodes = 0;
        eval::ControllerFactory factory;
        if (py::isinstance<py::str>(controller)) {
          args.controller = controller.cast<std::string>();
          if (args.controller == "policy") {
            throw py::value_error(
                "evaluate: controller 'policy': pass a loaded policy (truav.load_policy)");
          }
          factory = eval::MakeController;
        } else if (py::isinstance<PyPolicy>(controller)) {
          // Copied: the evaluation flies a policy of its own; the caller's stays usable.
          PyPolicy& p = controller.cast<PyPolicy&>();
          std::shared_ptr<policy::Policy> held;
          // truav-eval's name for a policy (common/eval/eval_factory.cc).
          const std::string name = "policy " + p.path;
          {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(p.mu);
            held = std::make_shared<policy::Policy>(p.policy);
          }
          factory = [held, name](const eval::EvalArgs&, const sim::SimParams&,
                                 const config::ControlConfig&,
                                 int) -> StatusOr<std::unique_ptr<control::Controller>> {
            return std::unique_ptr<control::Controller>(
                std::make_unique<policy::PolicyController>(*held, name));
          };
        } else if (PyCallable_Check(controller.ptr())) {
          // The caller's argument keeps the callable alive for the call; references to it are
          // taken with the GIL held (the factory runs without it).
          const py::handle fn = controller;
          factory = [fn](const eval::EvalArgs&, const sim::SimParams&, const config::ControlConfig&,
                         int) -> StatusOr<std::unique_ptr<control::Controller>> {
            py::gil_scoped_acquire acquire;
            return std::unique_ptr<control::Controller>(
                std::make_unique<CallableController>(py::reinterpret_borrow<py::object>(fn)));
          };
        } else {
          throw py::type_error(
              "evaluate: controller must be a loaded policy (truav.load_policy), 'pid', 'mpc' "
              "or a callable obs -> actions (got " +
              std::string(py::str(py::type::handle_of(controller).attr("__name__"))) + ")");
        }
        Status status;
        {
          py::gil_scoped_release release;
          status = eval::RunEval(args, factory);
        }
        if (!status.ok()) ThrowStatus(status, "evaluate");
        return ReadFile(out + "/summary.json");
      },
      py::arg("controller"), py::arg("config"), py::arg("episodes"), py::arg("seed"),
      py::arg("batch"), py::arg("out"));
}

}  // namespace truav::python

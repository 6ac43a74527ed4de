#include "common/python/vector_env.h"

#include <cmath>
#include <cstring>

#include "common/python/bindings.h"
#include "common/python/config_arg.h"
#include "common/random/rng.h"
#include "common/sim/params.h"

namespace truav::python {
namespace py = pybind11;

namespace {

// Beyond this many instances the arrays alone would take gigabytes.
constexpr int kMaxEnvs = 1 << 20;

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    s += std::to_string(a.shape(d));
    s += (a.ndim() == 1 ? "," : (d + 1 < a.ndim() ? ", " : ""));
  }
  return s + ")";
}

}  // namespace

VectorEnv::VectorEnv(const std::string& config, int num_envs, uint64_t seed)
    : num_envs_(num_envs), seed_(seed), seeded_(seed) {
  if (num_envs < 1 || num_envs > kMaxEnvs) {
    throw py::value_error("VectorEnv: num_envs must be in [1, " + std::to_string(kMaxEnvs) +
                          "] (got " + std::to_string(num_envs) + ")");
  }
  const config::RunConfig cfg = ValueOrThrow(LoadConfigArg(config, {"sim"}), "VectorEnv");
  params_ = sim::MakeParams(cfg.sim());
}

std::unique_lock<std::mutex> VectorEnv::Lock() {
  py::gil_scoped_release release;
  return std::unique_lock<std::mutex>(mu_);
}

void VectorEnv::CheckOpen(const char* where) const {
  if (closed_) throw std::runtime_error(std::string(where) + ": the environment is closed");
}

const sim::BatchEnv& VectorEnv::env(const char* where) const {
  CheckOpen(where);
  if (!env_) throw std::runtime_error(std::string(where) + ": call reset() first");
  return *env_;
}

void VectorEnv::Rebuild(uint64_t seed) {
  seed_ = seed;
  sim::BatchEnv::Options o;
  o.num_envs = num_envs_;
  o.seed = seed;
  o.auto_reset = true;
  o.initial = sim::InitialMode::kRandom;
  env_ = std::make_unique<sim::BatchEnv>(params_, o);  // instance i starts episode i
  ++generation_;
}

py::tuple VectorEnv::Observation() {
  const py::ssize_t n = num_envs_;
  py::array_t<double> obs({n, static_cast<py::ssize_t>(sim::kObsDim)});
  std::memcpy(obs.mutable_data(), env_->observations(), sizeof(double) * n * sim::kObsDim);
  py::array_t<uint64_t> ids(n);
  uint64_t* id = ids.mutable_data();
  for (int i = 0; i < num_envs_; ++i) id[i] = env_->episode_id(i);
  py::dict info;
  info["episode_id"] = ids;
  info["seed"] = py::int_(seed_);
  return py::make_tuple(obs, info);
}

py::tuple VectorEnv::Reset(std::optional<uint64_t> seed) {
  auto lock = Lock();
  CheckOpen("VectorEnv.reset");
  if (seed) {
    seeded_ = *seed;
    resets_ = 0;
    Rebuild(seeded_);
  } else {
    Rebuild(resets_ == 0 ? seeded_ : random::DeriveSeed(seeded_, resets_, kResetStream));
    ++resets_;
  }
  return Observation();
}

py::tuple VectorEnv::Step(const py::object& actions) {
  const char* where = "VectorEnv.step";
  // Checked before the lock: the actions are the caller's, whatever state the env is in.
  py::array raw = py::array::ensure(actions);
  if (!raw) {
    throw py::type_error(std::string(where) + ": actions must be an array of shape (" +
                         std::to_string(num_envs_) + ", 4) (got " +
                         std::string(py::str(py::type::handle_of(actions).attr("__name__"))) + ")");
  }
  if (raw.dtype().kind() != 'f' || (raw.dtype().itemsize() != 8 && raw.dtype().itemsize() != 4)) {
    throw py::type_error(std::string(where) + ": actions have dtype " +
                         std::string(py::str(raw.dtype())) + ", expected float64 (or float32)");
  }
  if (raw.ndim() != 2 || raw.shape(0) != num_envs_ || raw.shape(1) != sim::kActDim) {
    throw py::value_error(std::string(where) + ": actions have shape " + ShapeText(raw) +
                          ", expected (" + std::to_string(num_envs_) + ", " +
                          std::to_string(sim::kActDim) + ") (num_envs, action size)");
  }
  // float64 and C-contiguous: the caller's buffer itself; else one converted copy.
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  const double* act = a.data();
  const size_t count = static_cast<size_t>(num_envs_) * sim::kActDim;
  for (size_t k = 0; k < count; ++k) {
    if (!std::isfinite(act[k])) {
      throw py::value_error(std::string(where) + ": actions[" + std::to_string(k / sim::kActDim) +
                            ", " + std::to_string(k % sim::kActDim) + "] is " +
                            (std::isnan(act[k]) ? "nan" : "infinite") +
                            ": actions must be finite (values outside [-1, 1] are clipped)");
    }
  }

  const py::ssize_t n = num_envs_;
  const py::ssize_t obs_dim = sim::kObsDim;
  py::array_t<double> obs({n, obs_dim}), final_obs({n, obs_dim});
  py::array_t<double> reward(n);
  py::array_t<bool> terminated(n), truncated(n), done(n);
  py::array_t<uint64_t> ids(n), final_ids(n);
  double* o = obs.mutable_data();
  double* fo = final_obs.mutable_data();
  double* r = reward.mutable_data();
  bool* te = terminated.mutable_data();
  bool* tr = truncated.mutable_data();
  bool* d = done.mutable_data();
  uint64_t* id = ids.mutable_data();
  uint64_t* fid = final_ids.mutable_data();

  auto lock = Lock();
  env(where);  // open and reset, or throws
  {
    py::gil_scoped_release release;
    for (int i = 0; i < num_envs_; ++i) fid[i] = env_->episode_id(i);
    env_->Step(act, &result_);
    std::memcpy(o, env_->observations(), sizeof(double) * n * obs_dim);
    std::memcpy(r, result_.reward.data(), sizeof(double) * n);
    for (int i = 0; i < num_envs_; ++i) {
      te[i] = result_.terminated[i] != 0;
      tr[i] = result_.truncated[i] != 0;
      d[i] = te[i] || tr[i];
      id[i] = env_->episode_id(i);
      if (d[i]) {
        std::memcpy(fo + i * obs_dim, result_.final_obs.data() + i * obs_dim,
                    sizeof(double) * obs_dim);
      } else {
        std::memset(fo + i * obs_dim, 0, sizeof(double) * obs_dim);
        fid[i] = 0;
      }
    }
  }
  py::dict info;
  info["episode_id"] = ids;
  info["final_obs"] = final_obs;
  info["_final_obs"] = done;
  info["final_episode_id"] = final_ids;
  info["_final_episode_id"] = done;
  return py::make_tuple(obs, reward, terminated, truncated, info);
}

void VectorEnv::Close() {
  auto lock = Lock();
  closed_ = true;
  env_.reset();
}

PidController::PidController(VectorEnv* env)
    : env_(env),
      pid_(env->params(), control::PidGains{}, env->num_envs()),
      episode_(env->num_envs(), 0) {}

py::array_t<double> PidController::Act() {
  const py::ssize_t n = env_->num_envs();
  py::array_t<double> actions({n, static_cast<py::ssize_t>(sim::kActDim)});
  double* a = actions.mutable_data();
  auto lock = env_->LockForController();
  const sim::BatchEnv& env = env_->env("PidController.act");
  const bool rebuilt = generation_ != env_->generation();
  for (int i = 0; i < env_->num_envs(); ++i) {
    if (rebuilt || episode_[i] != env.episode_id(i)) {
      pid_.Reset(i);
      episode_[i] = env.episode_id(i);
    }
  }
  generation_ = env_->generation();
  pid_.Act(env, a);
  return actions;
}

void BindVectorEnv(py::module_& m) {
  py::class_<VectorEnv>(m, "VectorEnv", R"doc(
The tilt-rotor transition as a vector environment (Gymnasium 1.x vector API, same-step autoreset).

VectorEnv(config, num_envs, seed=0): config is a path of a text-format config (configs/*.pbtxt)
or the config's text; its sim section is the environment. Observations are float64 arrays of
shape (num_envs, 12) (Eq. 10: y, z, u, v, w, roll, pitch, yaw, p, q, r, tilt), actions float64
(or float32) of shape (num_envs, 4) in [-1, 1] (outside is clipped; NaN or infinite refused),
rewards float64 and terminated / truncated bool of shape (num_envs,).

reset(seed=None) -> (obs, info): reset(seed=s) starts episode i of seed s on instance i, the
starts truav-eval --seed s flies as its episodes 0 .. num_envs-1; reset() without a seed starts
the episodes of the seed given last the first time, and new starts each later time.
info["episode_id"] is the episode id of each instance, info["seed"] the seed of the episodes.

step(actions) -> (obs, reward, terminated, truncated, info): one 0.02 s control step of every
instance. Autoreset, Gymnasium 1.x's same-step mode: where an episode ended (terminated: crashed
or left the bounds; truncated: reached max_episode_steps), obs holds the first observation of the
instance's next episode (the next id, in the order episodes finish, as truav-eval continues), and
info["final_obs"][i] the last observation of the one that ended, info["final_episode_id"][i] its
id, both where the masks info["_final_obs"] / info["_final_episode_id"] are set.
info["episode_id"] is the episode each instance flies now. The GIL is released while the batch
steps.
)doc")
      .def(py::init([](const std::string& config, int num_envs, const py::object& seed) {
             return std::make_unique<VectorEnv>(config, num_envs, SeedArg(seed, "VectorEnv: seed"));
           }),
           py::arg("config"), py::arg("num_envs"), py::arg("seed") = 0)
      .def(
          "reset",
          [](VectorEnv& e, const py::object& seed, const py::object& options) {
            if (!options.is_none()) {
              throw py::value_error("VectorEnv.reset: options are not supported (got " +
                                    std::string(py::repr(options)) + ")");
            }
            std::optional<uint64_t> s;
            if (!seed.is_none()) s = SeedArg(seed, "VectorEnv.reset: seed");
            return e.Reset(s);
          },
          py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &VectorEnv::Step, py::arg("actions"))
      .def("close", &VectorEnv::Close)
      .def_property_readonly("num_envs", &VectorEnv::num_envs)
      .def_property_readonly("seed", &VectorEnv::seed,
                             "The seed the current episodes were drawn with.")
      .def_property_readonly("closed", &VectorEnv::closed)
      .def_property_readonly("max_episode_steps", &VectorEnv::max_episode_steps);

  py::class_<PidController>(m, "PidController", R"doc(
The classical baseline (cascaded PID, truav-eval --controller pid) acting on a VectorEnv.

PidController(env).act() -> actions of shape (env.num_envs, 4) for the environment's current
state (it reads the full state, not only the observation). Its integrators restart for every
instance whose episode changed since the previous call, so call act() before every step.
)doc")
      .def(py::init([](VectorEnv& env) { return std::make_unique<PidController>(&env); }),
           py::arg("env"), py::keep_alive<1, 2>())
      .def("act", &PidController::Act);
}

}  // namespace truav::python

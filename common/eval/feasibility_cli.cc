#include "common/eval/feasibility_cli.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/config/load.h"
#include "common/control/feasibility.h"

namespace truav::eval {
namespace fs = std::filesystem;

void AddFeasibilityFlags(CLI::App& app, FeasibilityArgs* a) {
  AddEvalFlags(app, &a->eval);
  // truav-eval's --episodes means the episodes evaluated; here the episodes flown to find the
  // failures to search (when neither --finals nor --ids is given).
  app.remove_option(app.get_option("--episodes"));
  app.remove_option(app.get_option("--csv-episodes"));
  app.remove_option(app.get_option("--plot"));
  app.remove_option(app.get_option("--python"));
  app.remove_option(app.get_option("--plot-script"));
  app.add_option("--episodes,-n", a->episodes,
                 "Without --finals or --ids: fly the controller on episodes 0 .. n-1 of --seed "
                 "and search the ones it fails")
      ->capture_default_str();
  app.add_option("--finals", a->finals_path,
                 "Search the failed episodes (success 0) of this finals.csv (truav-eval's; give "
                 "the --seed it was evaluated on)");
  app.add_option("--ids", a->ids, "Search these episode ids (comma or space separated)")
      ->delimiter(',');
  app.add_flag("--all", a->all, "Search the starts the controller already flies to success too");
}

Status ValidateFeasibilityArgs(const FeasibilityArgs& a) {
  EvalArgs e = a.eval;
  e.episodes = std::max(1, a.episodes);
  e.csv_episodes = 0;
  RETURN_IF_ERROR(ValidateEvalArgs(e));
  if (a.episodes < 1 || a.episodes > 10'000'000) {
    return Status::InvalidArgument("--episodes: must be in [1, 10000000] (got {})", a.episodes);
  }
  if (!a.finals_path.empty() && !a.ids.empty()) {
    return Status::InvalidArgument("--finals, --ids: give at most one of them");
  }
  if (!a.finals_path.empty() && !fs::is_regular_file(a.finals_path)) {
    return Status::InvalidArgument("--finals: no such file '{}'", a.finals_path);
  }
  return Status::Ok();
}

StatusOr<std::vector<uint64_t>> FailedEpisodes(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::NotFound("{}: cannot open", path);
  std::string line;
  if (!std::getline(in, line)) return Status::InvalidArgument("{}: empty (no header)", path);
  // The columns of the header, so that the file is read by name.
  std::vector<std::string> columns;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) columns.push_back(c);
  }
  const auto find = [&](const std::string& name) {
    return static_cast<int>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  const int episode_col = find("episode"), success_col = find("success");
  if (episode_col >= static_cast<int>(columns.size()) ||
      success_col >= static_cast<int>(columns.size())) {
    return Status::InvalidArgument(
        "{}:1: not a finals.csv: the header has no 'episode' and 'success' columns", path);
  }
  std::vector<uint64_t> failed;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() != columns.size()) {
      return Status::InvalidArgument("{}:{}: {} cells, the header has {}", path, n, cells.size(),
                                     columns.size());
    }
    const std::string& s = cells[success_col];
    if (s != "0" && s != "1") {
      return Status::InvalidArgument("{}:{}: success: must be 0 or 1 (got '{}')", path, n, s);
    }
    uint64_t id = 0;
    try {
      size_t used = 0;
      id = std::stoull(cells[episode_col], &used);
      if (used != cells[episode_col].size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      return Status::InvalidArgument("{}:{}: episode: not an episode id ('{}')", path, n,
                                     cells[episode_col]);
    }
    if (s == "0") failed.push_back(id);
  }
  return failed;
}

std::vector<Flown> FlyRecorded(const sim::SimParams& params, control::Controller& controller,
                               uint64_t seed, sim::InitialMode initial,
                               const std::vector<uint64_t>& ids, int batch) {
  const int T = params.step_limit, A = sim::kActDim;
  std::vector<Flown> flown(ids.size());
  if (ids.empty()) return flown;
  sim::BatchEnv::Options o;
  o.num_envs = std::max(1, std::min<int>(batch, static_cast<int>(ids.size())));
  o.seed = seed;
  o.auto_reset = false;
  o.initial = initial;
  sim::BatchEnv env(params, o);
  const int n = env.num_envs();
  std::vector<size_t> slot(n);  // which start each instance flies
  std::vector<EpisodeAccumulator> acc(n);
  size_t next = 0;
  for (int i = 0; i < n; ++i) {
    env.Reset(i, ids[next]);
    controller.Reset(i);
    slot[i] = next++;
  }
  std::vector<double> actions(static_cast<size_t>(n) * A);
  std::vector<uint8_t> was_active(n);
  sim::StepResult r;
  size_t done = 0;
  while (done < ids.size()) {
    controller.Act(env, actions.data());
    for (int i = 0; i < n; ++i) was_active[i] = env.active(i);
    env.Step(actions.data(), &r);
    for (int i = 0; i < n; ++i) {
      if (!was_active[i]) continue;
      Flown& f = flown[slot[i]];
      const sim::Snapshot s = env.snapshot(i);
      f.actions.insert(f.actions.end(), s.action.begin(), s.action.end());
      acc[i].Add(s);
      if (!r.terminated[i] && !r.truncated[i]) continue;
      f.record = acc[i].Finish(ids[slot[i]], r.terminated[i] != 0, params);
      while (f.actions.size() < static_cast<size_t>(T) * A) {
        f.actions.insert(f.actions.end(), s.action.begin(), s.action.end());
      }
      acc[i].Clear();
      ++done;
      if (next < ids.size()) {
        env.Reset(i, ids[next]);
        controller.Reset(i);
        slot[i] = next++;
      }
    }
  }
  return flown;
}

namespace {

constexpr double kDeg = 180.0 / sim::kPi;

const char* FeasibilityCsvHeader() {
  return "episode,initial_success,saved,iterations,rollouts,seconds,crashed,steps,roll_deg,"
         "pitch_deg,yaw_deg,vx_m_s,y_m,z_m,attitude_margin_deg,altitude_margin_m,"
         "lateral_margin_m,speed_margin_m_s,worst_fraction";
}

std::string FeasibilityCsvRow(const control::FeasibilityResult& r, double seconds) {
  const control::FlightEnd& e = r.best;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%llu,%d,%d,%d,%llu,%.3f,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                "%.6g",
                static_cast<unsigned long long>(r.episode_id), r.initial_success ? 1 : 0,
                r.saved ? 1 : 0, r.iterations, static_cast<unsigned long long>(r.rollouts), seconds,
                e.crashed ? 1 : 0, e.steps, e.last.euler_rad.x() * kDeg,
                e.last.euler_rad.y() * kDeg, e.last.euler_rad.z() * kDeg, e.last.velocity_W.x(),
                e.last.position_W.y(), e.last.position_W.z(), e.attitude_margin_rad * kDeg,
                e.altitude_margin_m, e.lateral_margin_m, e.speed_margin_m_s, e.worst_fraction);
  return buf;
}

}  // namespace

Status RunFeasibility(const FeasibilityArgs& a, const ControllerFactory& factory) {
  RETURN_IF_ERROR(ValidateFeasibilityArgs(a));
  ASSIGN_OR_RETURN(config::RunConfig cfg, config::LoadRunConfig(a.eval.config_path, {"sim"}));
  ASSIGN_OR_RETURN(const config::ControlConfig control,
                   config::ControlSection(cfg, a.eval.config_path));
  *cfg.mutable_control() = control;
  const sim::SimParams params = sim::MakeParams(cfg.sim(), ScenarioFromArgs(a.eval));
  const control::FeasibilityOptions options =
      control::FeasibilityOptionsFromConfig(control.feasibility());
  if (Status s = control::ValidateFeasibilityOptions(options, params.step_limit); !s.ok()) {
    return s.WithPrefix(a.eval.config_path + ": control.feasibility");
  }
  const sim::InitialMode initial =
      a.eval.initial == "level" ? sim::InitialMode::kLevel : sim::InitialMode::kRandom;

  std::vector<uint64_t> ids = a.ids;
  const bool from_controller = a.finals_path.empty() && a.ids.empty();
  if (!a.finals_path.empty()) {
    ASSIGN_OR_RETURN(ids, FailedEpisodes(a.finals_path));
  } else if (from_controller) {
    for (int i = 0; i < a.episodes; ++i) ids.push_back(static_cast<uint64_t>(i));
  }
  const int batch = std::max(1, std::min<int>(a.eval.batch, std::max<int>(1, ids.size())));
  ASSIGN_OR_RETURN(std::unique_ptr<control::Controller> controller,
                   factory(a.eval, params, control, batch));
  spdlog::info("flying '{}' on {} episodes (seed {}) for the initial sequences", controller->name(),
               ids.size(), a.eval.seed);
  std::vector<Flown> flown = FlyRecorded(params, *controller, a.eval.seed, initial, ids, batch);
  std::vector<size_t> starts;
  for (size_t k = 0; k < flown.size(); ++k) {
    if (a.all || !a.finals_path.empty() || !a.ids.empty() || !flown[k].record.success) {
      starts.push_back(k);
    }
  }
  if (from_controller) {
    spdlog::info(
        "'{}' fails {} of {} episodes", controller->name(),
        std::count_if(flown.begin(), flown.end(), [](const Flown& f) { return !f.record.success; }),
        flown.size());
  }

  const fs::path out(a.eval.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return Status::Unavailable("--out: cannot create '{}': {}", a.eval.out_dir, ec.message());
  std::ostringstream table, sequences;
  table << FeasibilityCsvHeader() << '\n';
  sequences << "episode,step,a1,a2,a3,a4\n";
  control::FeasibilitySearch search(params, a.eval.seed, initial, options);
  using Clock = std::chrono::steady_clock;
  int saved = 0;
  for (size_t n = 0; n < starts.size(); ++n) {
    const Flown& f = flown[starts[n]];
    const auto t0 = Clock::now();
    const control::FeasibilityResult r = search.Search(f.record.episode_id, f.actions);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    saved += r.saved;
    table << FeasibilityCsvRow(r, seconds) << '\n';
    if (r.saved) {
      for (int t = 0; t < params.step_limit; ++t) {
        const double* s = &r.actions[static_cast<size_t>(t) * sim::kActDim];
        char buf[160];
        std::snprintf(buf, sizeof buf, "%llu,%d,%.17g,%.17g,%.17g,%.17g\n",
                      static_cast<unsigned long long>(r.episode_id), t, s[0], s[1], s[2], s[3]);
        sequences << buf;
      }
    }
    spdlog::info("start {}/{}: episode {} {} in {} iterations ({:.2f} s), worst bound at {:.2f}",
                 n + 1, starts.size(), r.episode_id, r.saved ? "saved" : "NOT saved", r.iterations,
                 seconds, r.best.worst_fraction);
  }
  RETURN_IF_ERROR(WriteFileAtomically((out / "feasibility.csv").string(), table.str()));
  RETURN_IF_ERROR(WriteFileAtomically((out / "sequences.csv").string(), sequences.str()));
  RETURN_IF_ERROR(WriteFileAtomically((out / "config.pbtxt").string(), config::ToText(cfg)));
  spdlog::info("saved {} of {} starts; results in {}", saved, starts.size(),
               fs::absolute(out).string());
  return Status::Ok();
}

}  // namespace truav::eval

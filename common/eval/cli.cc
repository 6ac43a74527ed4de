#include "common/eval/cli.h"

#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/config/load.h"
#include "common/control/mpc_controller.h"
#include "common/control/pid_controller.h"
#include "common/eval/criterion.h"
#include "common/eval/evaluate.h"
#include "common/sim/tilt.h"

namespace truav::eval {
namespace fs = std::filesystem;

void AddEvalFlags(CLI::App& app, EvalArgs* a) {
  app.add_option("--controller", a->controller,
                 "Classical controller to evaluate: pid, or mpc (model-predictive, options in the "
                 "config's control.mpc)")
      ->capture_default_str();
  app.add_option("--policy", a->policy_path,
                 "Evaluate a trained policy instead: a policy file or a learner checkpoint")
      ->each([a](const std::string&) { a->controller = "policy"; });
  app.add_option("--config", a->config_path, "Run config (text-format RunConfig)")
      ->capture_default_str();
  app.add_option("--episodes,-n", a->episodes, "Number of episodes")->capture_default_str();
  app.add_option("--seed", a->seed, "Seed of the initial states")->capture_default_str();
  app.add_option("--initial", a->initial, "Initial states: random (Table 2) or level")
      ->capture_default_str();
  app.add_option("--mass-scale", a->mass_scale, "Take-off mass x this (motors unchanged)")
      ->capture_default_str();
  app.add_option("--wheelbase-scale", a->wheelbase_scale, "lx and ly x this")
      ->capture_default_str();
  app.add_option("--tilt-schedule", a->tilt_schedule,
                 "linear, power, sine or quadratic (default: the config's)");
  app.add_option("--out", a->out_dir, "Output directory (must be absent or empty)")->required();
  app.add_flag("--force", a->force, "Write into a non-empty --out, replacing its files");
  app.add_option("--csv-episodes", a->csv_episodes,
                 "Episodes written to steps.csv, every step in full (0: none; finals.csv and "
                 "steps_agg.csv always cover every episode)")
      ->capture_default_str();
  app.add_option("--batch", a->batch, "Environment instances stepped at once")
      ->capture_default_str();
  app.add_flag("--plot", a->plot, "Plot steps.csv to plot.png with deploy/plot_eval.py");
  app.add_option("--python", a->python, "Python with matplotlib, for --plot")
      ->capture_default_str();
  app.add_option("--plot-script", a->plot_script, "Path of plot_eval.py")->capture_default_str();
  app.add_option("--log-level", a->log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
}

Status ValidateEvalArgs(const EvalArgs& a) {
  auto bad = [](const std::string& flag, const std::string& why) {
    return Status::InvalidArgument("{}: {}", flag, why);
  };
  if (a.controller == "policy") {
    if (a.policy_path.empty()) return bad("--policy", "must name a file");
    if (!fs::is_regular_file(a.policy_path)) {
      return bad("--policy", "no such file '" + a.policy_path + "'");
    }
  } else if (a.controller != "pid" && a.controller != "mpc") {
    return bad("--controller", "unknown controller '" + a.controller + "' (known: pid, mpc)");
  }
  if (a.config_path.empty()) return bad("--config", "must name a file");
  if (a.episodes < 1)
    return bad("--episodes", "must be >= 1 (got " + std::to_string(a.episodes) + ")");
  // Every episode's record is kept in memory until the summary is written.
  constexpr long long kMaxEpisodes = 10'000'000;
  if (a.episodes > kMaxEpisodes) {
    return bad("--episodes", "must be <= " + std::to_string(kMaxEpisodes) + " (got " +
                                 std::to_string(a.episodes) +
                                 "); for more, run several evaluations with different --seed");
  }
  if (a.initial != "random" && a.initial != "level") {
    return bad("--initial", "must be 'random' or 'level' (got '" + a.initial + "')");
  }
  if (!std::isfinite(a.mass_scale) || a.mass_scale <= 0) {
    return bad("--mass-scale",
               "must be a finite number > 0 (got " + std::to_string(a.mass_scale) + ")");
  }
  if (!std::isfinite(a.wheelbase_scale) || a.wheelbase_scale <= 0) {
    return bad("--wheelbase-scale",
               "must be a finite number > 0 (got " + std::to_string(a.wheelbase_scale) + ")");
  }
  if (!a.tilt_schedule.empty() &&
      sim::ParseTiltSchedule(a.tilt_schedule) == config::TILT_SCHEDULE_UNSPECIFIED) {
    return bad("--tilt-schedule",
               "must be linear, power, sine or quadratic (got '" + a.tilt_schedule + "')");
  }
  if (a.csv_episodes < 0) {
    return bad("--csv-episodes", "must be >= 0 (got " + std::to_string(a.csv_episodes) + ")");
  }
  if (a.batch < 1) return bad("--batch", "must be >= 1 (got " + std::to_string(a.batch) + ")");
  if (a.plot && a.csv_episodes == 0) return bad("--plot", "needs --csv-episodes > 0");
  if (a.plot && !fs::exists(a.plot_script)) {
    return bad("--plot-script", "no such file '" + a.plot_script + "'");
  }
  if (spdlog::level::from_str(a.log_level) == spdlog::level::off && a.log_level != "off") {
    return bad("--log-level", "unknown level '" + a.log_level + "'");
  }
  if (a.out_dir.empty()) return bad("--out", "must name a directory");
  std::error_code ec;
  const fs::path out(a.out_dir);
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) return bad("--out", "'" + a.out_dir + "' is not a directory");
    if (!fs::is_empty(out, ec) && !a.force) {
      return bad("--out",
                 "'" + a.out_dir + "' is not empty; refusing to overwrite results (use --force)");
    }
  }
  return Status::Ok();
}

sim::Scenario ScenarioFromArgs(const EvalArgs& a) {
  sim::Scenario s;
  s.mass_scale = a.mass_scale;
  s.wheelbase_scale = a.wheelbase_scale;
  if (!a.tilt_schedule.empty()) s.tilt_schedule = sim::ParseTiltSchedule(a.tilt_schedule);
  return s;
}

StatusOr<std::unique_ptr<control::Controller>> MakeController(const EvalArgs& a,
                                                              const sim::SimParams& params,
                                                              const config::ControlConfig& control,
                                                              int num_envs) {
  if (a.controller == "pid") {
    return std::unique_ptr<control::Controller>(
        std::make_unique<control::PidController>(params, control::PidGains{}, num_envs));
  }
  if (a.controller == "mpc") {
    return std::unique_ptr<control::Controller>(std::make_unique<control::MpcController>(
        params, control::MpcOptionsFromConfig(control.mpc()), num_envs));
  }
  if (a.controller == "policy") {
    return Status::InvalidArgument("--policy: this build of truav-eval cannot load policies");
  }
  return Status::InvalidArgument("--controller: unknown controller '{}'", a.controller);
}

namespace {

Status WriteFile(const fs::path& path, const std::string& text) {
  // Written to a temporary beside it and renamed, so a reader never sees half a file.
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Status::Unavailable("{}: cannot open for writing", tmp.string());
    f << text;
    if (!f.flush()) return Status::Unavailable("{}: write failed", tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Status::Unavailable("{}: {}", path.string(), ec.message());
  return Status::Ok();
}

}  // namespace

Status RunEval(const EvalArgs& a, const ControllerFactory& factory) {
  if (Status s = ValidateEvalArgs(a); !s.ok()) return s;
  StatusOr<config::RunConfig> cfg = config::LoadRunConfig(a.config_path, {"sim"});
  if (!cfg.ok()) return cfg.status();
  StatusOr<config::ControlConfig> control = config::ControlSection(cfg.value(), a.config_path);
  if (!control.ok()) return control.status();
  // config.pbtxt records the options the controllers flew with.
  *cfg.value().mutable_control() = control.value();
  const sim::SimParams params = sim::MakeParams(cfg.value().sim(), ScenarioFromArgs(a));

  EvalOptions o;
  o.episodes = a.episodes;
  o.seed = a.seed;
  o.initial = a.initial == "level" ? sim::InitialMode::kLevel : sim::InitialMode::kRandom;
  o.batch = a.batch;
  o.csv_episodes = a.csv_episodes;
  auto controller = factory(a, params, control.value(), BatchSize(o));
  if (!controller.ok()) return controller.status();

  const fs::path out(a.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return Status::Unavailable("--out: cannot create '{}': {}", a.out_dir, ec.message());

  const fs::path csv_path = out / "steps.csv";
  std::ofstream csv;
  if (o.csv_episodes > 0) {
    csv.open(csv_path, std::ios::trunc);
    if (!csv) return Status::Unavailable("{}: cannot open for writing", csv_path.string());
  }

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto last_report = t0;
  o.progress = [&](int done, int successes) {
    const auto now = Clock::now();
    if (done < o.episodes && now - last_report < std::chrono::seconds(1)) return;
    last_report = now;
    const double s = std::chrono::duration<double>(now - t0).count();
    spdlog::info("episodes {}/{}, success {:.1f} %, {:.0f} episodes/s", done, o.episodes,
                 100.0 * successes / done, done / std::max(s, 1e-9));
  };
  spdlog::info("evaluating '{}' on {} episodes ({} initial states, seed {}, config {})",
               a.controller, a.episodes, a.initial, a.seed, a.config_path);
  StepAggregates steps;
  const std::vector<EpisodeRecord> records =
      RunEpisodes(params, *controller.value(), o, o.csv_episodes > 0 ? &csv : nullptr, &steps);
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (csv.is_open()) {
    csv.close();
    if (!csv) return Status::Unavailable("{}: write failed", csv_path.string());
  }

  Summary summary = Summarize(records);
  summary.set_controller(controller.value()->name());
  summary.set_config_path(a.config_path);
  summary.set_seed(a.seed);
  summary.set_initial(a.initial);
  summary.set_tilt_schedule(sim::TiltScheduleName(params.tilt_schedule));
  summary.set_mass_scale(a.mass_scale);
  summary.set_wheelbase_scale(a.wheelbase_scale);
  summary.set_wall_time_s(wall_s);
  summary.set_episodes_per_s(records.size() / std::max(wall_s, 1e-9));
  if (cfg.value().has_dist()) {
    *summary.mutable_criterion() = JudgeCriterion(summary, cfg.value().dist().stop_at_criterion());
  }

  google::protobuf::util::JsonPrintOptions json;
  json.add_whitespace = true;
  json.always_print_primitive_fields = true;
  json.preserve_proto_field_names = true;
  std::string text;
  if (auto st = google::protobuf::util::MessageToJsonString(summary, &text, json); !st.ok()) {
    return Status::Internal("summary.json: {}", st.ToString());
  }
  if (Status s = WriteFile(out / "summary.json", text); !s.ok()) return s;
  if (Status s = WriteFile(out / "config.pbtxt", config::ToText(cfg.value())); !s.ok()) return s;
  std::ostringstream finals, aggregates;
  WriteFinalsCsv(finals, records);
  steps.Write(aggregates);
  if (Status s = WriteFile(out / "finals.csv", finals.str()); !s.ok()) return s;
  if (Status s = WriteFile(out / "steps_agg.csv", aggregates.str()); !s.ok()) return s;
  spdlog::info("success rate {:.1f} % ({}/{}), final pitch {:.2f} +- {:.2f} deg, speed {:.2f} m/s",
               100.0 * summary.success_rate(), summary.successes(), summary.episodes(),
               summary.final_pitch_deg().mean(), summary.final_pitch_deg().std(),
               summary.final_speed_m_s().mean());
  spdlog::info("results in {}", fs::absolute(out).string());

  if (a.plot) {
    const std::string cmd = "'" + a.python + "' '" + a.plot_script + "' '" + csv_path.string() +
                            "' '" + (out / "plot.png").string() + "'";
    spdlog::info("plotting: {}", cmd);
    if (std::system(cmd.c_str()) != 0) return Status::Unavailable("--plot: '{}' failed", cmd);
  }
  return Status::Ok();
}

}  // namespace truav::eval

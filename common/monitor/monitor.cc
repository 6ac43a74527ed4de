#include "common/monitor/monitor.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <cstdio>

#include "common/proc/process.h"

namespace truav::monitor {
namespace {

namespace pb = google::protobuf;

// Without a sample for this long (the learner publishes at least every few seconds, also while
// it waits), the table says the learner has gone quiet.
constexpr double kSilentLearnerS = 15;

double Age(MonitorView::TimePoint now, MonitorView::TimePoint t) {
  return std::chrono::duration<double>(now - t).count();
}

void Put(pb::Struct* s, const std::string& key, double v) {
  (*s->mutable_fields())[key].set_number_value(v);
}
void Put(pb::Struct* s, const std::string& key, const std::string& v) {
  (*s->mutable_fields())[key].set_string_value(v);
}
void PutBool(pb::Struct* s, const std::string& key, bool v) {
  (*s->mutable_fields())[key].set_bool_value(v);
}

}  // namespace

MonitorView::MonitorView(uint32_t domain_id, std::string run_tag, double actor_timeout_s)
    : domain_id_(domain_id),
      run_tag_(std::move(run_tag)),
      actor_timeout_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(actor_timeout_s))) {}

void MonitorView::OnStatus(const dds::ActorStatus& s, TimePoint now) {
  actors_[s.actor_id] = {s, now};
}

void MonitorView::OnMetrics(const dds::LearnerMetrics& m, TimePoint now) {
  metrics_ = m;
  metrics_received_ = now;
}

void MonitorView::OnParticipants(const std::vector<dds::DiscoveredParticipant>& all) {
  members_.clear();
  for (const dds::DiscoveredParticipant& p : all) {
    if (p.self || proc::UserDataField(p.user_data, "tag") != run_tag_) continue;
    members_.push_back(
        {proc::UserDataField(p.user_data, "role"), proc::UserDataField(p.user_data, "id"),
         proc::UserDataField(p.user_data, "pid"), proc::UserDataField(p.user_data, "host")});
  }
}

int MonitorView::participants_with_role(const std::string& role) const {
  int n = 0;
  for (const Member& m : members_) n += m.role == role ? 1 : 0;
  return n;
}

bool MonitorView::Alive(const ActorEntry& a, TimePoint now) const {
  return now - a.received <= actor_timeout_;
}

std::string MonitorView::Table(TimePoint now) const {
  std::string out;
  char line[512];
  int alive = 0;
  double rate = 0;
  for (const auto& [id, a] : actors_) {
    if (!Alive(a, now)) continue;
    ++alive;
    rate += a.status.env_steps_per_s;
  }
  std::snprintf(line, sizeof line,
                "truav run '%s' (domain %u): %d learner / %d actor participants; actors alive %d, "
                "%.0f env steps/s\n",
                run_tag_.c_str(), domain_id_, participants_with_role("learner"),
                participants_with_role("actor"), alive, rate);
  out += line;
  if (metrics_) {
    const dds::LearnerMetrics& m = *metrics_;
    std::snprintf(line, sizeof line,
                  "learner: iter %llu, %llu env steps, return %.3f (std %.3f), length %.1f, "
                  "survived %.0f%%, %.0f steps/s\n"
                  "         policy loss %.4g, value loss %.4g, entropy %.3f, KL %.4g, clip %.3f; "
                  "wait %.2f s update %.2f s dds %.4f s; %.0f s ago\n",
                  static_cast<unsigned long long>(m.iteration),
                  static_cast<unsigned long long>(m.env_steps), m.return_mean, m.return_std,
                  m.episode_length_mean, 100 * m.survival_rate, m.env_steps_per_s, m.policy_loss,
                  m.value_loss, m.entropy, m.approx_kl, m.clip_fraction, m.time_wait_s,
                  m.time_update_s, m.time_dds_s, Age(now, metrics_received_));
    out += line;
    std::snprintf(
        line, sizeof line,
        "         segments used %llu, dropped %llu: invalid %llu, stale %llu, ahead %llu, "
        "duplicate %llu, seq jump %llu, wrong length %llu, log-prob mismatch %llu; "
        "status invalid %llu\n",
        static_cast<unsigned long long>(m.segments_used),
        static_cast<unsigned long long>(m.segments_dropped),
        static_cast<unsigned long long>(m.segments_invalid),
        static_cast<unsigned long long>(m.segments_stale),
        static_cast<unsigned long long>(m.segments_ahead),
        static_cast<unsigned long long>(m.segments_duplicate),
        static_cast<unsigned long long>(m.segments_seq_jump),
        static_cast<unsigned long long>(m.segments_wrong_shape),
        static_cast<unsigned long long>(m.segments_logprob_mismatch),
        static_cast<unsigned long long>(m.status_invalid));
    out += line;
    const double age = Age(now, metrics_received_);
    if (!m.wait_reason.empty()) {
      std::snprintf(line, sizeof line, "STALLED for %.0f s: %s\n", m.wait_s + age,
                    m.wait_reason.c_str());
      out += line;
    } else if (age > kSilentLearnerS) {
      std::snprintf(line, sizeof line,
                    "STALLED? no metrics for %.0f s: the learner is stopped, hung or unreachable\n",
                    age);
      out += line;
    }
  } else {
    out += "learner: no metrics yet\n";
  }
  out +=
      "  actor  alive  host              pid      envs  steps/s   version  lag  episodes  "
      "return    length  survived  rejected  failed\n";
  for (const auto& [id, a] : actors_) {
    const dds::ActorStatus& s = a.status;
    const long long lag = metrics_ ? static_cast<long long>(metrics_->policy_version) -
                                         static_cast<long long>(s.policy_version)
                                   : 0;
    std::snprintf(line, sizeof line,
                  "  %5u  %-5s  %-16.16s  %-7d  %4u  %8.0f  %7llu  %3lld  %8llu  %8.3f  %6.1f  "
                  "%7.0f%%  %8llu  %6llu\n",
                  s.actor_id, Alive(a, now) ? "yes" : "no", s.host.c_str(), s.pid, s.num_envs,
                  s.env_steps_per_s, static_cast<unsigned long long>(s.policy_version), lag,
                  static_cast<unsigned long long>(s.episodes), s.return_mean, s.episode_length_mean,
                  100 * s.survival_rate, static_cast<unsigned long long>(s.messages_rejected),
                  static_cast<unsigned long long>(s.segments_failed));
    out += line;
  }
  // Which weights an actor refused, for the actors that refused any.
  for (const auto& [id, a] : actors_) {
    const dds::ActorStatus& s = a.status;
    if (s.messages_rejected == 0) continue;
    std::snprintf(line, sizeof line,
                  "  actor %u refused weights: %llu invalid, %llu undecodable, %llu not newer\n",
                  s.actor_id, static_cast<unsigned long long>(s.weights_invalid),
                  static_cast<unsigned long long>(s.weights_undecodable),
                  static_cast<unsigned long long>(s.weights_not_newer));
    out += line;
  }
  return out;
}

// {"domain_id", "run_tag", "participants": [{"role", "id", "pid", "host"}],
//  "actors_alive", "env_steps_per_s", "actors": [{"actor_id", "alive", "age_s", "host", "pid",
//  "num_envs", "env_steps_per_s", "env_steps", "episodes", "segments_sent", "policy_version",
//  "policy_lag", "return_mean", "return_std", "episode_length_mean", "survival_rate",
//  "messages_rejected"}], "learner": null | {metrics fields..., "age_s"}}
std::string MonitorView::Json(TimePoint now) const {
  pb::Struct root;
  Put(&root, "domain_id", domain_id_);
  Put(&root, "run_tag", run_tag_);
  pb::ListValue* members = (*root.mutable_fields())["participants"].mutable_list_value();
  for (const Member& m : members_) {
    pb::Struct* s = members->add_values()->mutable_struct_value();
    Put(s, "role", m.role);
    Put(s, "id", m.id);
    Put(s, "pid", m.pid);
    Put(s, "host", m.host);
  }
  int alive = 0;
  double rate = 0;
  pb::ListValue* actors = (*root.mutable_fields())["actors"].mutable_list_value();
  for (const auto& [id, a] : actors_) {
    const dds::ActorStatus& st = a.status;
    const bool is_alive = Alive(a, now);
    alive += is_alive ? 1 : 0;
    rate += is_alive ? st.env_steps_per_s : 0;
    pb::Struct* s = actors->add_values()->mutable_struct_value();
    Put(s, "actor_id", st.actor_id);
    PutBool(s, "alive", is_alive);
    Put(s, "age_s", Age(now, a.received));
    Put(s, "host", st.host);
    Put(s, "pid", st.pid);
    Put(s, "num_envs", st.num_envs);
    Put(s, "env_steps_per_s", st.env_steps_per_s);
    Put(s, "env_steps", static_cast<double>(st.env_steps));
    Put(s, "episodes", static_cast<double>(st.episodes));
    Put(s, "segments_sent", static_cast<double>(st.segments_sent));
    Put(s, "policy_version", static_cast<double>(st.policy_version));
    if (metrics_) {
      Put(s, "policy_lag",
          static_cast<double>(metrics_->policy_version) - static_cast<double>(st.policy_version));
    }
    Put(s, "return_mean", st.return_mean);
    Put(s, "return_std", st.return_std);
    Put(s, "episode_length_mean", st.episode_length_mean);
    Put(s, "survival_rate", st.survival_rate);
    Put(s, "messages_rejected", static_cast<double>(st.messages_rejected));
    Put(s, "weights_invalid", static_cast<double>(st.weights_invalid));
    Put(s, "weights_undecodable", static_cast<double>(st.weights_undecodable));
    Put(s, "weights_not_newer", static_cast<double>(st.weights_not_newer));
    Put(s, "segments_failed", static_cast<double>(st.segments_failed));
  }
  Put(&root, "actors_alive", alive);
  Put(&root, "env_steps_per_s", rate);
  if (metrics_) {
    const dds::LearnerMetrics& m = *metrics_;
    pb::Struct* s = (*root.mutable_fields())["learner"].mutable_struct_value();
    Put(s, "iteration", static_cast<double>(m.iteration));
    Put(s, "env_steps", static_cast<double>(m.env_steps));
    Put(s, "policy_version", static_cast<double>(m.policy_version));
    Put(s, "episodes", static_cast<double>(m.episodes));
    Put(s, "return_mean", m.return_mean);
    Put(s, "return_std", m.return_std);
    Put(s, "return_min", m.return_min);
    Put(s, "return_max", m.return_max);
    Put(s, "episode_length_mean", m.episode_length_mean);
    Put(s, "survival_rate", m.survival_rate);
    Put(s, "policy_loss", m.policy_loss);
    Put(s, "value_loss", m.value_loss);
    Put(s, "entropy", m.entropy);
    Put(s, "approx_kl", m.approx_kl);
    Put(s, "clip_fraction", m.clip_fraction);
    Put(s, "explained_variance", m.explained_variance);
    Put(s, "learning_rate", m.learning_rate);
    Put(s, "env_steps_per_s", m.env_steps_per_s);
    Put(s, "time_wait_s", m.time_wait_s);
    Put(s, "time_update_s", m.time_update_s);
    Put(s, "time_dds_s", m.time_dds_s);
    Put(s, "wall_time_s", m.wall_time_s);
    Put(s, "actors_alive", m.actors_alive);
    Put(s, "segments_used", static_cast<double>(m.segments_used));
    Put(s, "segments_dropped", static_cast<double>(m.segments_dropped));
    Put(s, "segments_invalid", static_cast<double>(m.segments_invalid));
    Put(s, "segments_stale", static_cast<double>(m.segments_stale));
    Put(s, "segments_ahead", static_cast<double>(m.segments_ahead));
    Put(s, "segments_duplicate", static_cast<double>(m.segments_duplicate));
    Put(s, "segments_seq_jump", static_cast<double>(m.segments_seq_jump));
    Put(s, "segments_wrong_shape", static_cast<double>(m.segments_wrong_shape));
    Put(s, "segments_logprob_mismatch", static_cast<double>(m.segments_logprob_mismatch));
    Put(s, "status_invalid", static_cast<double>(m.status_invalid));
    Put(s, "wait_reason", m.wait_reason);
    Put(s, "wait_s", m.wait_s);
    Put(s, "age_s", Age(now, metrics_received_));
  } else {
    (*root.mutable_fields())["learner"].set_null_value(pb::NULL_VALUE);
  }
  std::string json;
  pb::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  (void)pb::util::MessageToJsonString(root, &json, options);
  return json;
}

}  // namespace truav::monitor

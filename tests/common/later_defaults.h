// The schema defaults of the learn and dist fields added since config format version 1, written out
// by hand: what a kept version 1 file must read as (tests of the format upgrades).
#pragma once

#include "truav/dist.pb.h"
#include "truav/learn.pb.h"

namespace truav::testing {

inline void SetLaterLearnDefaults(config::LearnConfig* l) {
  l->set_final_learning_rate_fraction(0);  // version 2
  l->set_hard_start_fraction(0);           // version 3
  l->set_hard_start_pool_size(1024);
  l->set_hard_start_max_replays(3);
  l->set_start_curriculum_iterations(0);
  l->set_start_curriculum_initial_scale(0.5);
  l->set_gamma_ramp_iterations(0);
  l->set_gamma_initial(0.99);
  l->set_imitation_episodes(0);
  l->set_imitation_epochs(10);
  l->set_imitation_minibatch_rows(1024);
  l->set_imitation_learning_rate(1e-3);
  l->set_imitation_action_noise(0);
  l->set_imitation_rounds(3);
  l->set_desired_kl(0);
  l->set_learning_rate_min(1e-5);
  l->set_learning_rate_max(1e-2);
}

// The same for the dist fields added since version 1 (in a file that has their message).
inline void SetLaterDistDefaults(config::DistConfig* d) {
  if (d->has_stop_at_criterion()) d->mutable_stop_at_criterion()->set_stop_success_rate(0);
}

}  // namespace truav::testing

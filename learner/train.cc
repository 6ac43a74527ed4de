#include "learner/train.h"

namespace truav::learner {

Status Train(ExperienceSource& source, Learner& learner, int iterations,
             const std::function<void(const IterationReport&)>& on_iteration) {
  SegmentBatch batch;
  for (int i = 0; i < iterations; ++i) {
    Status s = source.Collect(learner.policy(), &batch);
    if (!s.ok()) return s;
    StatusOr<UpdateStats> u = learner.Update(batch);
    if (!u.ok()) return u.status();
    IterationReport r;
    r.iteration = learner.iteration();
    r.update = u.value();
    r.episodes = static_cast<int>(batch.episodes.size());
    for (const EpisodeSummary& e : batch.episodes) {
      r.mean_episode_return += e.total_reward;
      r.mean_episode_length += e.length;
      r.terminated_fraction += e.terminated ? 1.0 : 0.0;
    }
    if (r.episodes > 0) {
      r.mean_episode_return /= r.episodes;
      r.mean_episode_length /= r.episodes;
      r.terminated_fraction /= r.episodes;
    }
    if (on_iteration) on_iteration(r);
  }
  return Status::Ok();
}

}  // namespace truav::learner

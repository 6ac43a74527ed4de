#include "learner/train.h"

namespace truav::learner {

Status Train(ExperienceSource& source, Learner& learner, int iterations,
             const std::function<void(const IterationReport&)>& on_iteration) {
  SegmentBatch batch;
  for (int i = 0; i < iterations; ++i) {
    RETURN_IF_ERROR(source.Collect(learner.policy(), &batch));
    ASSIGN_OR_RETURN(const UpdateStats u, learner.Update(batch));
    IterationReport r;
    r.iteration = learner.iteration();
    r.update = u;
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

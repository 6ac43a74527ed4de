// Orthogonal initialisation (Saxe et al. 2014), as in the usual PPO implementations: each weight
// matrix is a (semi-)orthogonal matrix times a gain, biases are 0.
#pragma once

#include "common/policy/mlp.h"
#include "common/random/rng.h"

namespace truav::learner {

// Writes shape.num_params() values at params: hidden layers with gain hidden_gain (sqrt(2) for
// ReLU), the output layer with output_gain (0.01 for the policy mean, 1 for the value).
void OrthogonalInit(const policy::MlpShape& shape, double hidden_gain, double output_gain,
                    random::Rng& rng, float* params);

}  // namespace truav::learner

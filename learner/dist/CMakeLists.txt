# truav_learner_dist: the learner side of a distributed run (DdsExperienceSource, the learner
# process loop, metrics.csv) and what every distributed process does at start (process.h).
add_library(truav_learner_dist STATIC
  process.cc
  dds_experience_source.cc
  metrics_csv.cc
  learner_process.cc
  criterion.cc
)
target_link_libraries(truav_learner_dist PUBLIC truav_learner truav_eval truav_dds)

add_executable(truav-learner main.cc)
target_link_libraries(truav-learner PRIVATE truav_learner_dist CLI11::CLI11)

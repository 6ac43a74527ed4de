# The processes of a distributed run besides the learner (learner/dist): the actor loop (actor.h,
# truav-actor), the launcher (launch.h, truav-launch) and the monitor (monitor.h, truav-monitor),
# each a library with a thin main.
add_library(truav_actor STATIC
  actor.cc
  monitor.cc
)
target_include_directories(truav_actor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(truav_actor PUBLIC truav_learner_dist)

add_executable(truav-actor actor_main.cc)
target_link_libraries(truav-actor PRIVATE truav_actor CLI11::CLI11)

# The launcher finds the learner and actor programs next to itself or where the build put them.
# --secure runs deploy/security/make_identities.sh from the source tree.
add_library(truav_launch STATIC launch.cc launch_security.cc)
target_link_libraries(truav_launch PUBLIC truav_learner_dist truav_proc)
target_compile_definitions(truav_launch PRIVATE
  TRUAV_LEARNER_BIN="$<TARGET_FILE:truav-learner>"
  TRUAV_ACTOR_BIN="$<TARGET_FILE:truav-actor>"
  TRUAV_IDENTITY_SCRIPT="${PROJECT_SOURCE_DIR}/deploy/security/make_identities.sh")
add_executable(truav-launch launch_main.cc)
target_link_libraries(truav-launch PRIVATE truav_launch CLI11::CLI11)
add_dependencies(truav-launch truav-learner truav-actor)

add_executable(truav-monitor monitor_main.cc)
target_link_libraries(truav-monitor PRIVATE truav_actor CLI11::CLI11)

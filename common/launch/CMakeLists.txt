# truav_launch (namespace truav::launch): one command for a whole run (learner, actors, --secure
# identities). It starts truav-learner and truav-actor from its own folder.
add_library(truav_launch STATIC launch.cc launch_security.cc)
target_link_libraries(truav_launch PUBLIC truav_proc truav_config PRIVATE truav_warnings)
add_executable(truav-launch launch_main.cc)
target_link_libraries(truav-launch PRIVATE truav_launch CLI11::CLI11 truav_warnings)
add_dependencies(truav-launch truav-learner truav-actor)

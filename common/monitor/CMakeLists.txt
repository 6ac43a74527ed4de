# truav_monitor (namespace truav::monitor): a run's members, metrics and actors, as a table or a
# JSON snapshot.
add_library(truav_monitor STATIC monitor.cc)
target_link_libraries(truav_monitor PUBLIC truav_proc truav_config PRIVATE truav_warnings)
add_executable(truav-monitor monitor_main.cc)
target_link_libraries(truav-monitor PRIVATE truav_monitor CLI11::CLI11 truav_warnings)

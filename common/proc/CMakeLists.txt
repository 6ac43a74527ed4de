# truav_proc (namespace truav::proc): what every truav process does at start (log level, stop
# signals, the run it joins, its participant) and child-process supervision.
add_library(truav_proc STATIC process.cc supervisor.cc)
target_link_libraries(truav_proc PUBLIC truav_dds truav_proto PRIVATE truav_warnings)

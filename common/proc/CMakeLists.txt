# truav_proc: child-process supervision for truav-launch.
add_library(truav_proc STATIC supervisor.cc)
target_include_directories(truav_proc PUBLIC ${PROJECT_SOURCE_DIR})

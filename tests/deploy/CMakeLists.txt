# The experiment pipeline's Python side (deploy/truavlib, the plan and claims of
# deploy/experiments, the robustness cases, deploy/experiments.sh's checks), as unittest modules run
# with the system Python, which has numpy and matplotlib. test_tools and test_driver run truav-config from this build: build it
# first (cmake --build build --target truav-config truav-eval truav-launch).
set(TRUAV_PYTHON /usr/bin/python3)
foreach(module test_stats test_claims test_plan test_evaldata test_tools test_driver test_report
       test_configure test_verdict test_cases test_ceilings)
  add_test(NAME DeployPython.${module}
           COMMAND ${TRUAV_PYTHON} -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # No __pycache__ in the source tree.
  set_tests_properties(DeployPython.${module} PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/deploy;PYTHONDONTWRITEBYTECODE=1;TRUAV_BUILD_DIR=${PROJECT_BINARY_DIR}")
endforeach()

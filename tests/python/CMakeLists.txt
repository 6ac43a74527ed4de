# The Python module truav (common/python) and the PyTorch peer (deploy/torch_ppo.py), as
# unittest modules run with the Python the module is built for. They run truav-eval and
# truav_env_bench of this build (TRUAV_BUILD_DIR), and import the module from <build>/python.
if(NOT TARGET truav_python)
  return()
endif()
foreach(module test_vector_env test_policy test_evaluate test_peer test_bench)
  add_test(NAME Python.${module}
           COMMAND ${TRUAV_PYTHON_EXECUTABLE} -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # No __pycache__ in the source tree.
  set_tests_properties(Python.${module} PROPERTIES LABELS python TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/deploy;PYTHONDONTWRITEBYTECODE=1;TRUAV_BUILD_DIR=${PROJECT_BINARY_DIR};TRUAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()

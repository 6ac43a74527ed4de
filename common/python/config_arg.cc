#include "common/python/config_arg.h"

#include <filesystem>

#include "common/config/load.h"

namespace truav::python {
namespace py = pybind11;

bool IsConfigText(const std::string& config) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(config, ec)) return false;
  return config.find_first_of("{:\n") != std::string::npos;
}

StatusOr<config::RunConfig> LoadConfigArg(const std::string& config,
                                          const std::vector<std::string>& required) {
  if (config.empty()) {
    return Status::InvalidArgument("config: empty (give a config file's path or its text)");
  }
  if (IsConfigText(config)) return config::ParseRunConfig(config, "<config text>", required);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(config, ec)) {
    return Status::NotFound("config: no such file '{}' (give a config file's path or its text)",
                            config);
  }
  return config::LoadRunConfig(config, required);
}

void ThrowStatus(const Status& status, const std::string& where) {
  const std::string message = where.empty() ? status.message() : where + ": " + status.message();
  PyErr_SetString(
      status.code() == StatusCode::kNotFound ? PyExc_FileNotFoundError : PyExc_ValueError,
      message.c_str());
  throw py::error_already_set();
}

}  // namespace truav::python

namespace truav::python {

uint64_t SeedArg(const pybind11::handle& seed, const std::string& where) {
  if (!PyLong_Check(seed.ptr()) || PyBool_Check(seed.ptr())) {
    throw py::type_error(where + ": must be an int (got " +
                         std::string(py::str(py::type::handle_of(seed).attr("__name__"))) + ")");
  }
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(seed.ptr(), &overflow);
  if (overflow < 0 || (overflow == 0 && v < 0)) {
    throw py::value_error(where + ": must be >= 0 (got " + std::string(py::str(seed)) + ")");
  }
  if (overflow == 0) return static_cast<uint64_t>(v);
  const unsigned long long u = PyLong_AsUnsignedLongLong(seed.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(where + ": must be < 2**64 (got " + std::string(py::str(seed)) + ")");
  }
  return u;
}

}  // namespace truav::python

#include "errors.h"

#include <string>

#include "bindings.h"

namespace cspz::python {
namespace {

// Set by bind_errors at import; the module keeps them alive.
PyObject* corruption_error = nullptr;
PyObject* unsupported_error = nullptr;

PyObject* exception_for(StatusCode code) {
  switch (code) {
    case StatusCode::kInvalidArgument:
      return PyExc_ValueError;
    case StatusCode::kNotFound:
      return PyExc_FileNotFoundError;
    case StatusCode::kCorruption:
      return corruption_error;
    case StatusCode::kUnsupported:
      return unsupported_error;
    case StatusCode::kIOError:
      return PyExc_OSError;
    case StatusCode::kOk:
    case StatusCode::kInternal:
      break;
  }
  return PyExc_RuntimeError;
}

}  // namespace

void raise(const Status& status) {
  PyErr_SetString(exception_for(status.code()), status.message().c_str());
  throw py::error_already_set();
}

void bind_errors(py::module_& m) {
  const auto add = [&m](const char* name, const char* doc, PyObject* base) {
    PyObject* type = PyErr_NewExceptionWithDoc((std::string("cspz.") + name).c_str(), doc, base, nullptr);
    if (type == nullptr) throw py::error_already_set();
    m.add_object(name, type);  // the module takes a reference of its own; this one lives as long
    return type;
  };
  corruption_error =
      add("CorruptionError", "A file's bytes disagree with the .cspz format or with their checksum.", PyExc_OSError);
  unsupported_error = add("UnsupportedError",
                          "A well-formed file or request beyond what this build handles: a newer format, an "
                          "unknown codec or mask scheme.",
                          PyExc_Exception);
}

}  // namespace cspz::python

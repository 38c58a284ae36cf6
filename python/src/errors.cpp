// Errors across the boundary: the command line's bad input becomes decant.InputError (a
// ValueError) with the command line's message; a Python skill's or model's own exception
// comes back as itself.
#include <exception>
#include <stdexcept>
#include <string_view>

#include "apps/input_errors.hpp"
#include "bindings.hpp"
#include "engine/plugin/plugin_error.hpp"

namespace decant::python {

namespace {
thread_local int engine_call_depth = 0;
// Owned by the thread that raised it, deleted only with the GIL held.
thread_local py::error_already_set* kept_error = nullptr;
thread_local std::string kept_message;
}  // namespace

EngineCall::Mark::Mark() {
  ++engine_call_depth;
  forget_python_error();
}
EngineCall::Mark::~Mark() { --engine_call_depth; }
EngineCall::EngineCall() = default;
EngineCall::~EngineCall() = default;

bool python_callbacks_allowed() { return engine_call_depth > 0; }

void keep_python_error(py::error_already_set&& error, const std::string& message) {
  forget_python_error();
  kept_error = new py::error_already_set(std::move(error));
  kept_message = message;
}

void forget_python_error() {
  delete kept_error;
  kept_error = nullptr;
  kept_message.clear();
}

bool restore_python_error(const char* what) {
  if (!kept_error || std::string_view(what).find(kept_message) == std::string_view::npos) return false;
  kept_error->restore();
  forget_python_error();
  return true;
}

void bind_errors(py::module_& m) {
  // Never destroyed: the exception type lives as long as the interpreter may raise it.
  static auto* input_error = new py::exception<void>(m, "InputError", PyExc_ValueError);
  input_error->attr("__module__") = "decant";
  input_error->doc() =
      "Bad input: a malformed scene, snapshot, CSV or model file, parameters out of bounds, an unknown "
      "skill. The message is the one the decant command line prints (naming the file and the field).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const plugin::PluginError& e) {
      if (restore_python_error(e.what())) return;  // a Python skill or model raised it: raise it again
      if (cli::is_bad_input(e)) PyErr_SetString(input_error->ptr(), e.what());
      else PyErr_SetString(PyExc_RuntimeError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(input_error->ptr(), e.what());
    } catch (const std::exception& e) {
      if (!cli::is_bad_input(e)) throw;  // pybind11's own translation (RuntimeError, ...)
      PyErr_SetString(input_error->ptr(), e.what());
    }
  });
}

}  // namespace decant::python

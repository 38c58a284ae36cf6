// The decant Python module: one bind_* function per area of the library, and what the
// areas share: the plugin registry, the rule for releasing the GIL, the Python types of
// the high-level state, and the Simulation wrapper.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "engine/measure.hpp"
#include "engine/plugin/decant_plugin.h"
#include "engine/plugin/registry.hpp"
#include "engine/simulation.hpp"

namespace decant::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_engine(py::module_& m);
void bind_render(py::module_& m);
void bind_plugins(py::module_& m);
void bind_python_plugins(py::module_& m);
void bind_models(py::module_& m);
void bind_planning(py::module_& m);

// --- The GIL and the engine's threads ---------------------------------------------------

// Wraps every call into the engine that may run long or call back into Python: marks this
// thread as one that came from Python (only such threads may run a Python skill or model;
// the engine's TBB workers never are), then releases the GIL so that the engine's threads
// and other Python threads run. Python callbacks take the GIL back for their own duration.
class EngineCall {
 public:
  EngineCall();
  ~EngineCall();
  EngineCall(const EngineCall&) = delete;
  EngineCall& operator=(const EngineCall&) = delete;

 private:
  struct Mark {
    Mark();
    ~Mark();
  } mark_;
  py::gil_scoped_release release_;
};

// Whether the current thread is inside an EngineCall (see above).
bool python_callbacks_allowed();

// A Python exception raised by a Python skill or model while the engine ran: the callback
// turns it into an error status with `message` and keeps it here, and the error the engine
// then throws (naming that message) is translated back into this exception, its type and
// traceback intact. Call with the GIL.
void keep_python_error(py::error_already_set&& error, const std::string& message);
// Makes the kept exception the current Python error if `what` (the engine's error) came
// from it; returns whether it did.
bool restore_python_error(const char* what);
void forget_python_error();

// --- Shared values ----------------------------------------------------------------------

// The registry every binding uses: the plugins shipped beside the module, then each
// folder of DECANT_PLUGIN_PATH; Python skills and models join it. Lives for the process.
plugin::PluginRegistry& registry();

// Held (with the GIL) by every call that uses the registry's skills and models while it
// runs without the GIL; adding plugins meanwhile would move what they refer to, so
// add_to_registry (below) refuses then. Both are only touched with the GIL held.
class RegistryUse {
 public:
  RegistryUse();
  ~RegistryUse();
  RegistryUse(const RegistryUse&) = delete;
  RegistryUse& operator=(const RegistryUse&) = delete;
};
// Raises RuntimeError when a RegistryUse is alive (in another thread). Call with the GIL.
void check_registry_writable(const char* what);

// decant.State(x, z, theta, w_cc, w_tc) (a named tuple) from and to the engine's.
py::object to_python(const HighLevelState& s);
HighLevelState state_from_python(const py::handle& value, const char* what);
// decant.SceneInfo: the facts of decant_scene_info as a named tuple.
py::object to_python(const decant_scene_info& scene);

// A Scene given as a decant.Scene, a path or a dict.
SceneDef scene_from_python(const py::handle& value);

// os.fspath(path) (a str or an os.PathLike) as text.
std::string path_text(const py::handle& path);
bool is_path(const py::handle& value);
// json.dumps(value) and json.loads(text): dicts meet the library's JSON readers.
std::string json_text(const py::handle& value);
py::object from_json_text(const std::string& text);

// The Simulation behind decant.Simulation: the engine's, plus the buffers its positions
// and velocities arrays view (N x 3, float32, rows in particle-id order), refreshed after
// every change of the state. Their memory never moves while the object lives.
class PySimulation {
 public:
  PySimulation(const SceneDef& scene, int threads);

  Simulation& engine() { return sim_; }
  const Simulation& engine() const { return sim_; }
  // Copies the state into the arrays' buffers; call after the state changed.
  void refresh();
  // Replaces the state (same particle count, or std::invalid_argument), then refreshes.
  void set_state(const State& state);

  const std::vector<float>& positions() const { return positions_; }
  const std::vector<float>& velocities() const { return velocities_; }

  // One call at a time may use the engine's state: Busy holds it, or raises RuntimeError
  // naming what else is running (e.g. a Python skill calling sim.step from run_skill).
  class Busy {
   public:
    Busy(PySimulation& sim, const char* what);
    ~Busy();
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;

   private:
    PySimulation& sim_;
  };

 private:
  Simulation sim_;
  std::vector<float> positions_, velocities_;
  std::atomic<const char*> busy_{nullptr};
};

}  // namespace decant::python

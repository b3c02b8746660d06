// SPDX-License-Identifier: MIT
// _pelletdem: the compiled half of `import pelletdem` (python/pelletdem/__init__.py holds the
// rest). It runs a scenario through the same path as `pelletdem run` (load, validate, build,
// run_simulation) and returns the summary as JSON text; input errors raise ValueError with the
// JSON pointer, an unstable run RuntimeError, a failed write OSError.
#include <pybind11/pybind11.h>

#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <pelletdem/error.hpp>
#include <pelletdem/interruption.hpp>
#include <pelletdem/plugin_registry.hpp>
#include <pelletdem/run_driver.hpp>
#include <pelletdem/scenario.hpp>
#include <string>

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

/// The scenario from its JSON text (`base_dir`: where its relative paths start) or a file.
pelletdem::Scenario load(const std::string& json_text, const std::string& file,
                         const std::string& base_dir, pelletdem::PluginRegistry& registry) {
  if (!file.empty()) return pelletdem::load_scenario_file(file, registry);
  nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
  if (doc.is_discarded()) throw pelletdem::InputError("/", "the scenario is not valid JSON");
  return pelletdem::load_scenario(std::move(doc), base_dir, registry);
}

/// `on_progress` (None or a callable taking progress.json's text) runs with the GIL at each
/// report, `interval` wall seconds apart. Ctrl-C (Python's SIGINT) or an exception from the
/// callback stops the run after its step, as SIGINT stops `pelletdem run` (outputs, summary
/// "interrupted" and a checkpoint written), and is raised here when the run has ended.
std::string run(const std::string& json_text, const std::string& file, const std::string& base_dir,
                const std::string& out_dir, int threads, bool overwrite, bool quiet,
                const py::object& on_progress, double interval) {
  std::optional<py::error_already_set> raised;  // Ctrl-C or the callback's exception
  try {
    pelletdem::PluginRegistry registry;
    registry.load_default_locations();
    pelletdem::Scenario scenario = load(json_text, file, base_dir, registry);
    pelletdem::Run built = pelletdem::build_run(scenario, registry);
    pelletdem::RunOptions options;
    options.out_dir = out_dir.empty() ? fs::path("out") / scenario.name() : fs::path(out_dir);
    options.threads = threads;
    options.overwrite = overwrite;
    options.quiet = quiet;
    options.progress_interval_s = interval;
    options.on_progress = [&](const nlohmann::json& progress) {
      if (raised) return;
      py::gil_scoped_acquire gil;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (!on_progress.is_none()) on_progress(progress.dump());
      } catch (py::error_already_set& e) {
        raised.emplace(std::move(e));
        pelletdem::set_interrupt_signal(SIGINT);
      }
    };
    nlohmann::json summary;
    {
      py::gil_scoped_release release;  // a run takes minutes: other Python threads go on
      summary = pelletdem::run_simulation(scenario, built, options);
    }
    if (raised) {
      pelletdem::set_interrupt_signal(0);  // the next run starts clean
      throw std::move(*raised);
    }
    summary["output_directory"] = options.out_dir.string();
    return summary.dump();
  } catch (const pelletdem::InputError& e) {
    throw py::value_error(e.pointer() + ": " + e.rule());
  } catch (const pelletdem::RunError& e) {
    throw std::runtime_error("unstable at step " + std::to_string(e.step()) + ": " + e.cause());
  } catch (const pelletdem::IoError& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

void validate(const std::string& json_text, const std::string& file, const std::string& base_dir) {
  try {
    pelletdem::PluginRegistry registry;
    registry.load_default_locations();
    pelletdem::Scenario scenario = load(json_text, file, base_dir, registry);
    pelletdem::Run built = pelletdem::build_run(scenario, registry);
    (void)pelletdem::check_run_plan(scenario, built);
  } catch (const pelletdem::InputError& e) {
    throw py::value_error(e.pointer() + ": " + e.rule());
  } catch (const pelletdem::IoError& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

}  // namespace

PYBIND11_MODULE(_pelletdem, m) {
  m.doc() = "pelletdem's compiled core: run and validate scenarios (see pelletdem.run)";
  m.def("run", &run, py::arg("json_text"), py::arg("file"), py::arg("base_dir"), py::arg("out_dir"),
        py::arg("threads"), py::arg("overwrite"), py::arg("quiet"), py::arg("on_progress"),
        py::arg("interval"));
  m.def("validate", &validate, py::arg("json_text"), py::arg("file"), py::arg("base_dir"));
}

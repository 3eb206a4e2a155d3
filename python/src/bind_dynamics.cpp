// phm._core.dynamics: paper §3 — simulate a degradation mode (or the whole mode table) of the
// drivetrain, or any component model file ("phm.dynamics.model"), into NumPy arrays.
#include "common.hpp"

#include <phm/dynamics.hpp>

namespace phm::python {
namespace {

using namespace phm::dynamics;

py::dict stats_dict(const IntegrationStats& s) {
  return py::dict(py::arg("status") = std::string(to_string(s.status)), py::arg("steps") = s.steps,
                  py::arg("rhs_evaluations") = s.rhs_evaluations, py::arg("events") = s.events,
                  py::arg("time_events") = s.time_events, py::arg("end_time") = s.end_time);
}

py::dict record_dict(ModeRecord&& r) {
  py::dict d;
  d["name"] = r.name;
  d["healthy"] = r.healthy;
  d["mode_index"] = r.mode_index;
  d["t"] = std::move(r.t);
  d["phi"] = std::move(r.phi);
  d["omega"] = std::move(r.omega);
  d["alpha"] = std::move(r.alpha);
  d["alpha_clean"] = std::move(r.alpha_clean);
  d["motor_phi"] = std::move(r.motor_phi);
  d["motor_omega"] = std::move(r.motor_omega);
  d["motor_alpha"] = std::move(r.motor_alpha);
  d["drive_torque"] = std::move(r.drive_torque);
  d["friction_torque"] = std::move(r.friction_torque);
  d["disturbance_torque"] = std::move(r.disturbance_torque);
  d["friction_mode"] = std::move(r.friction_mode);
  d["stats"] = stats_dict(r.stats);
  return d;
}

Config config_argument(const py::object& config) {
  return config.is_none() ? Config{} : config_from_json(json_argument(config, "config"));
}

py::dict simulate_one(const py::object& mode, const py::object& config, std::size_t mode_index) {
  const Config c = config_argument(config);
  const Mode chosen = py::isinstance<py::str>(mode) ? find_mode(c.modes, mode.cast<std::string>())
                                                    : mode_from_json(json_argument(mode, "mode"));
  ModeRecord r;
  {
    py::gil_scoped_release release;
    r = simulate_mode(c.drivetrain, chosen, mode_index, c.scenario);
  }
  return record_dict(std::move(r));
}

py::list simulate_all(const py::object& config) {
  const Config c = config_argument(config);
  std::vector<ModeRecord> records;
  {
    py::gil_scoped_release release;
    records = run_scenario(c.drivetrain, c.modes, c.scenario);
  }
  py::list out;
  for (auto& r : records) out.append(record_dict(std::move(r)));
  return out;
}

py::dict simulate_model_file(const py::object& doc) {
  const rotational::ModelFile file = rotational::model_from_json(json_argument(doc, "model"));
  const rotational::Model model = file.build();
  rotational::Result r;
  {
    py::gil_scoped_release release;
    r = rotational::simulate(model, file.options);
  }
  py::dict columns;
  for (std::size_t j = 0; j < r.names.size(); ++j) columns[py::str(r.names[j])] = Vector(r.values.col(static_cast<Index>(j)));
  py::list events;
  for (const auto& e : r.events)
    events.append(py::dict(py::arg("time") = e.time, py::arg("component") = e.component,
                           py::arg("from") = static_cast<int>(e.from), py::arg("to") = static_cast<int>(e.to)));
  py::dict d;
  d["t"] = std::move(r.t);
  d["columns"] = columns;
  d["names"] = r.names;
  d["events"] = events;
  d["status"] = std::string(to_string(r.status));
  d["steps"] = r.steps;
  d["rhs_evaluations"] = r.rhs_evaluations;
  return d;
}

}  // namespace

void bind_dynamics(py::module_& m) {
  m.def("paper_modes", [] { return from_json(modes_to_json(paper_modes())); }, "Table 2 of the paper: M0-M9 as dicts");
  m.def("default_config", [] { return from_json(dynamics::config_to_json(Config{})); },
        "drivetrain, modes and scenario of the reference scenario (docs/dynamics.md §3)");
  m.def("simulate_mode", &simulate_one,
        "simulate one mode (a name of the configuration's table or a mode dict) as the scenario does",
        py::arg("mode"), py::arg("config") = py::none(), py::arg("mode_index") = 0);
  m.def("run_scenario", &simulate_all, "simulate every mode of the configuration (in parallel)",
        py::arg("config") = py::none());
  m.def("simulate_model", &simulate_model_file, "run a component model document (\"phm.dynamics.model\")",
        py::arg("model"));
}

}  // namespace phm::python

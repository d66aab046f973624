// _hexsim: the C++ entry points of hexsim for Python (pybind11). The package hexsim
// (python/hexsim/) wraps them into the documented API (docs/python.md); this file only
// converts values and errors and releases the GIL while a flight, a sweep or a file read
// runs, so that runs from several Python threads fly at once.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bridge/schema/yaml_schema.h"
#include "bridge/wire/check.h"
#include "sim/app/csv_table.h"
#include "sim/app/metrics.h"
#include "sim/app/render_command.h"
#include "sim/app/runner.h"
#include "sim/app/scenario.h"
#include "sim/app/sweep.h"
#include "sim/model_params.h"
#include "sim/vehicle_params.h"

namespace py = pybind11;

namespace hexsim::python {
namespace {

// The exception classes of hexsim/_errors.py, looked up when an error crosses.
[[noreturn]] void Raise(const char* class_name, const std::string& message) {
  const py::object cls = py::module_::import("hexsim._errors").attr(class_name);
  PyErr_SetString(cls.ptr(), message.c_str());
  throw py::error_already_set();
}

// Runs `body`, turning the C++ errors of bad input into `input_class` (a subclass of
// hexsim.InputError) and those of a model file into hexsim.ModelError.
template <class F>
auto Translating(const char* input_class, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const InputError& e) {
    Raise(input_class, e.what());
  } catch (const sim::ModelError& e) {
    Raise("ModelError", e.what());
  }
}

// A Python value as a YAML node: None, bool, int, float, str, lists and tuples, dicts
// with string keys, and anything with __float__ (numpy scalars). `where` names the
// value's place in messages.
YAML::Node ToYaml(const py::handle& value, const std::string& where) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>());
  if (py::isinstance<py::int_>(value)) return YAML::Node(value.cast<long long>());
  if (py::isinstance<py::float_>(value)) {
    const double v = value.cast<double>();
    if (!std::isfinite(v)) Raise("InputError", where + ": " + std::to_string(v) + " is not a finite number");
    return YAML::Node(schema::FormatDouble(v));
  }
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& item : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first)) {
        Raise("InputError", where + ": key " + py::repr(item.first).cast<std::string>() + " is not a string");
      }
      const std::string key = item.first.cast<std::string>();
      map[key] = ToYaml(item.second, where.empty() ? key : where + "." + key);
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node list(YAML::NodeType::Sequence);
    size_t i = 0;
    for (const auto& item : value) list.push_back(ToYaml(item, where + "[" + std::to_string(i++) + "]"));
    return list;
  }
  if (py::hasattr(value, "__float__")) {
    const std::string kind =
        py::hasattr(value, "dtype") ? py::str(value.attr("dtype").attr("kind")).cast<std::string>() : "";
    if (kind == "b") return YAML::Node(value.attr("__bool__")().cast<bool>());
    if (kind == "i" || kind == "u") return YAML::Node(value.attr("__int__")().cast<long long>());
    return ToYaml(py::float_(value.attr("__float__")()), where);
  }
  Raise("InputError", where + ": cannot write a " + py::str(value.get_type().attr("__name__")).cast<std::string>() +
                          " as YAML");
}

// YAML text of a node (block style for mappings, flow style when `flow`).
std::string YamlText(const YAML::Node& node, bool flow) {
  YAML::Emitter out;
  if (flow) out << YAML::Flow;
  out << node;
  return out.c_str();
}

// A JSON value (metrics, summaries) as Python objects.
py::object FromJson(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : j) list.append(FromJson(item));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (auto it = j.begin(); it != j.end(); ++it) dict[py::str(it.key())] = FromJson(it.value());
      return dict;
    }
    default:
      return py::none();
  }
}

// A scenario as Python holds it: its source (a file, or YAML text with a name standing
// for the file), the overrides applied to it in order, the room model its dispersions
// scale, and the scenario they load to (validated, dispersions drawn).
class PyScenario {
 public:
  static PyScenario FromFile(const std::string& path, const std::vector<std::string>& overrides,
                             const std::string& model) {
    PyScenario s;
    s.path_ = path;
    s.overrides_ = overrides;
    s.model_ = model.empty() ? sim::DefaultRoomModelPath() : model;
    s.Reload();
    return s;
  }
  static PyScenario FromText(const std::string& text, const std::string& name,
                             const std::vector<std::string>& overrides, const std::string& model) {
    PyScenario s;
    s.text_ = text;
    s.name_ = name;
    s.overrides_ = overrides;
    s.model_ = model.empty() ? sim::DefaultRoomModelPath() : model;
    s.Reload();
    return s;
  }

  // Sets `key` (a dotted path) to `value` as `hexsim run --set key=value` does; the
  // scenario is unchanged when the result does not validate.
  void Set(const std::string& key, const py::handle& value) {
    const std::string text = py::isinstance<py::str>(value) ? value.cast<std::string>()
                                                            : YamlText(ToYaml(value, key), true);
    overrides_.push_back(key + "=" + text);
    try {
      Reload();
    } catch (...) {
      overrides_.pop_back();
      throw;
    }
  }

  // The scenario for `seed` (the scenario's own when empty): loaded again with the seed
  // as its last override, so that its dispersions are drawn for that seed.
  app::Scenario ForSeed(std::optional<uint64_t> seed) const {
    if (!seed) return loaded_;
    std::vector<std::string> overrides = overrides_;
    overrides.push_back("seed=" + std::to_string(*seed));
    return Load(overrides);
  }

  // The source's YAML with the overrides applied (dispersions kept): a file a sweep can
  // fly.
  std::string SourceYaml() const {
    return Translating("ScenarioError", [&] {
      YAML::Node root = path_.empty() ? schema::ParseYamlText(text_, name_) : schema::LoadYamlFile(path_);
      for (const std::string& assignment : overrides_) schema::ApplyOverride(root, assignment);
      return YamlText(root, false) + "\n";
    });
  }

  const app::Scenario& loaded() const { return loaded_; }
  const std::string& path() const { return path_; }
  const std::string& text() const { return text_; }
  const std::string& source_name() const { return name_; }
  const std::vector<std::string>& overrides() const { return overrides_; }
  const std::string& model() const { return model_; }

 private:
  app::Scenario Load(const std::vector<std::string>& overrides) const {
    return Translating("ScenarioError", [&] {
      return path_.empty() ? app::LoadScenarioText(text_, name_, overrides, model_)
                           : app::LoadScenario(path_, overrides, model_);
    });
  }
  void Reload() { loaded_ = Load(overrides_); }

  std::string path_;  // empty for a scenario from text
  std::string text_;
  std::string name_;
  std::vector<std::string> overrides_;
  std::string model_;
  app::Scenario loaded_;
};

// Video rendering sets MuJoCo's global error handler: one video at a time.
std::mutex g_render_mutex;

// One flight (runner.h RunScenario), then its video when asked; returns the outcome as
// a dict for hexsim.run.
py::dict Run(const PyScenario& scenario, const std::string& out_dir, std::optional<uint64_t> seed,
             bool video, const std::string& fsw, const std::string& fsw_config, double timeout_s,
             bool realtime, const std::string& gs_key, bool insecure_gs, const std::string& gs_capture) {
  const app::Scenario s = scenario.ForSeed(seed);
  app::RunConfig config;
  config.out_dir = out_dir;
  config.fsw_path = fsw;
  config.fsw_config_path = fsw_config.empty() ? app::DefaultFswConfigPath() : fsw_config;
  config.room_model_path = scenario.model();
  config.realtime = realtime;
  config.answer_timeout_s = timeout_s;
  config.progress = false;
  config.gs_key_path = gs_key;
  config.insecure_gs = insecure_gs;
  config.gs_capture_path = gs_capture;
  app::RunOutcome outcome;
  int render_code = -1;
  Translating("InputError", [&] {
    py::gil_scoped_release release;
    outcome = app::RunScenario(s, config);
    if ((video || s.render.enabled) && outcome.sim_time_s > 0.0) {
      const std::lock_guard<std::mutex> lock(g_render_mutex);
      render_code = app::RenderRunDirectory(out_dir, "", s.render, app::VideoFlags{}, s.faults,
                                            config.room_model_path);
    }
    return 0;
  });
  py::dict d;
  d["exit_code"] = outcome.exit_code;
  d["message"] = outcome.message;
  d["metrics"] = FromJson(outcome.metrics);
  d["sim_time_s"] = outcome.sim_time_s;
  d["wall_time_s"] = outcome.wall_time_s;
  d["startup_wall_s"] = outcome.startup_wall_s;
  d["flight_wall_s"] = outcome.flight_wall_s;
  d["fsw_peak_rss_mb"] = outcome.fsw_peak_rss_mb;
  d["fsw_exited"] = outcome.fsw_exit.exited;
  d["fsw_signaled"] = outcome.fsw_exit.signaled;
  d["fsw_exit_code"] = outcome.fsw_exit.code;
  d["fsw_signal"] = outcome.fsw_exit.signal;
  d["fsw_exit"] = outcome.fsw_exit.exited || outcome.fsw_exit.signaled ? outcome.fsw_exit.Describe() : "";
  d["fsw_stderr_tail"] = outcome.fsw_stderr_tail;
  d["render_code"] = render_code;
  d["seed"] = s.seed;
  d["scenario"] = s.name;
  return d;
}

// A CSV file of a run directory (csv_table.h): (column names in order, {name: float64
// array or list of str}, whether a cut-short last line was dropped).
py::tuple ReadCsv(const std::string& path) {
  std::optional<app::CsvTable> table;
  Translating("InputError", [&] {
    py::gil_scoped_release release;
    table = app::CsvTable::Read(path);
    return 0;
  });
  py::dict columns;
  for (const std::string& name : table->columns()) {
    if (table->IsNumeric(name)) {
      const std::vector<double>& values = table->Column(name);
      py::array_t<double> array(static_cast<py::ssize_t>(values.size()));
      std::copy(values.begin(), values.end(), array.mutable_data());
      columns[py::str(name)] = array;
    } else {
      columns[py::str(name)] = py::cast(table->TextColumn(name));
    }
  }
  return py::make_tuple(table->columns(), columns, table->truncated_last_line());
}

// A sweep (sweep.h) from its file: planned into `out_dir`, this shard's runs flown (each
// a `hexsim run` process of `hexsim_path`, `jobs` at once), then merged when this is the
// only shard. Returns {"complete", "pass", "missing", "summary", "runs", "skipped",
// "failed"}.
py::dict Sweep(const std::string& sweep_path, const std::string& out_dir, int jobs, int shard, int shards,
               const std::string& hexsim_path, const std::string& fsw, const std::string& gs_key,
               bool insecure_gs, bool progress) {
  app::SweepCounts counts;
  app::SweepVerdict verdict;
  Translating("InputError", [&] {
    const app::SweepSpec spec = app::ReadSweep(sweep_path);
    py::gil_scoped_release release;
    const app::SweepPlan plan = app::PlanSweep(spec);
    app::WritePlan(plan, out_dir);
    app::SweepExecution execution;
    execution.jobs = jobs;
    execution.shard = shard;
    execution.shards = shards;
    execution.hexsim_path = hexsim_path;
    execution.fsw_path = fsw;
    execution.gs_key_path = gs_key;
    execution.insecure_gs = insecure_gs;
    execution.run_timeout_s = spec.run_timeout_s;
    execution.progress = progress;
    counts = app::ExecuteSweep(plan, out_dir, execution);
    if (shards == 1) verdict = app::MergeSweep(out_dir);
    return 0;
  });
  py::dict d;
  d["runs"] = counts.runs;
  d["skipped"] = counts.skipped;
  d["failed"] = counts.failed;
  d["complete"] = verdict.complete;
  d["pass"] = verdict.pass;
  d["missing"] = verdict.missing;
  d["summary"] = FromJson(verdict.summary);
  return d;
}

// MergeSweep of a sweep directory whose shards ran elsewhere.
py::dict Merge(const std::string& dir) {
  app::SweepVerdict verdict;
  Translating("InputError", [&] {
    py::gil_scoped_release release;
    verdict = app::MergeSweep(dir);
    return 0;
  });
  py::dict d;
  d["complete"] = verdict.complete;
  d["pass"] = verdict.pass;
  d["missing"] = verdict.missing;
  d["summary"] = FromJson(verdict.summary);
  return d;
}

}  // namespace
}  // namespace hexsim::python

PYBIND11_MODULE(_hexsim, m) {
  using namespace hexsim;
  using namespace hexsim::python;
  m.doc() = "The C++ entry points of hexsim; use the package hexsim (docs/python.md).";
  // Errors that escape a binding cross as hexsim's exceptions, with the C++ message.
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const py::error_already_set&) {
      throw;
    } catch (const InputError& e) {
      PyErr_SetString(py::module_::import("hexsim._errors").attr("InputError").ptr(), e.what());
    } catch (const sim::ModelError& e) {
      PyErr_SetString(py::module_::import("hexsim._errors").attr("ModelError").ptr(), e.what());
    } catch (const OutputError& e) {
      PyErr_SetString(py::module_::import("hexsim._errors").attr("OutputError").ptr(), e.what());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(py::module_::import("hexsim._errors").attr("HexsimError").ptr(), e.what());
    }
  });

  py::class_<PyScenario>(m, "Scenario")
      .def_static("from_file", &PyScenario::FromFile, py::arg("path"), py::arg("overrides"), py::arg("model"))
      .def_static("from_text", &PyScenario::FromText, py::arg("text"), py::arg("name"), py::arg("overrides"),
                  py::arg("model"))
      .def("set", &PyScenario::Set, py::arg("key"), py::arg("value"))
      .def("source_yaml", &PyScenario::SourceYaml)
      .def("dump", [](const PyScenario& s) { return app::DumpScenario(s.loaded()); })
      .def("copy", [](const PyScenario& s) { return PyScenario(s); })
      .def_property_readonly("path", &PyScenario::path)
      .def_property_readonly("text", &PyScenario::text)
      .def_property_readonly("source_name", &PyScenario::source_name)
      .def_property_readonly("overrides", &PyScenario::overrides)
      .def_property_readonly("model", &PyScenario::model)
      .def_property_readonly("name", [](const PyScenario& s) { return s.loaded().name; })
      .def_property_readonly("description", [](const PyScenario& s) { return s.loaded().description; })
      .def_property_readonly("duration_s", [](const PyScenario& s) { return s.loaded().duration_s; })
      .def_property_readonly("seed", [](const PyScenario& s) { return s.loaded().seed; })
      .def_property_readonly("file", [](const PyScenario& s) { return s.loaded().file; })
      .def_property_readonly("fsw_yaml", [](const PyScenario& s) { return YamlText(s.loaded().fsw, false); })
      .def_property_readonly("dispersed", [](const PyScenario& s) {
        py::list list;
        for (const app::DrawnValue& v : s.loaded().dispersed) list.append(py::make_tuple(v.name, v.text));
        return list;
      });

  m.def("yaml_text", [](const py::handle& value, bool flow) { return YamlText(ToYaml(value, ""), flow); },
        py::arg("value"), py::arg("flow") = false);
  m.def("run", &Run, py::arg("scenario"), py::arg("out_dir"), py::arg("seed"), py::arg("video"), py::arg("fsw"),
        py::arg("fsw_config"), py::arg("timeout_s"), py::arg("realtime"), py::arg("gs_key"), py::arg("insecure_gs"),
        py::arg("gs_capture"));
  m.def("read_csv", &ReadCsv, py::arg("path"));
  m.def("error_metrics", [](const std::string& run_dir, double start_s, double end_s) {
    app::MetricsOptions options;
    options.start_s = start_s;
    options.end_s = end_s;
    return FromJson(Translating("InputError", [&] { return app::ComputeErrorMetrics(run_dir, options); }));
  }, py::arg("run_dir"), py::arg("start_s"), py::arg("end_s"));
  m.def("camera_statuses", [](const std::string& path) {
    return FromJson(Translating("InputError", [&] { return app::CountCameraStatuses(path); }));
  }, py::arg("path"));
  m.def("fsw_counters", [](const std::string& path) { return FromJson(app::ReadFswCounters(path)); },
        py::arg("path"));
  m.def("fsw_time_at_sim_zero_s", [](const std::string& run_dir) {
    return Translating("InputError", [&] { return app::FswTimeAtSimZero_s(run_dir); });
  }, py::arg("run_dir"));
  m.def("sweep", &Sweep, py::arg("sweep_path"), py::arg("out_dir"), py::arg("jobs"), py::arg("shard"),
        py::arg("shards"), py::arg("hexsim_path"), py::arg("fsw"), py::arg("gs_key"), py::arg("insecure_gs"),
        py::arg("progress"));
  m.def("merge_sweep", &Merge, py::arg("dir"));
  m.def("default_fsw_config_path", &app::DefaultFswConfigPath);
  m.attr("DEFAULT_ANSWER_TIMEOUT_S") = app::RunConfig{}.answer_timeout_s;
  m.def("default_room_model_path", &sim::DefaultRoomModelPath);
}

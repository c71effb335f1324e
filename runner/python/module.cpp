// The strand Python module: the kernel's Simulation and plugin loader driven from Python, with
// numpy arrays in and out. Nothing here steps or evaluates physics: a run is Simulation::run
// (or Simulation::resume when a run continues), exactly what the runner calls, so a config gives
// the same numbers to the bit in both.
//
// Every run() builds a fresh model instance and kernel Simulation with time.t_end = until and
// continues from the previous run's in-memory checkpoint, i.e. the runner's --restart path
// (bit-identical to an uninterrupted run, tested by the kernel). The GIL is released while
// the kernel steps; it is taken back for the callback and, every 20 ms, to let a SIGINT raise
// KeyboardInterrupt, which stops the run after the current step as SIGINT stops the runner.
#include <fmt/format.h>
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include <Eigen/Eigenvalues>
#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "strand/error.hpp"
#include "strand/io/config.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/output.hpp"
#include "strand/run/run_request.hpp"
#include "strand/run/simulation.hpp"
#include "strand/time/scheme.hpp"

namespace py = pybind11;

namespace {

// The exception types (module attributes, alive as long as the module).
struct Exceptions {
  PyObject *error, *config, *plugin, *blow_up, *failed;
};
Exceptions exceptions{};

PyObject* new_exception(py::module_& m, const char* name, py::handle bases, const char* doc) {
  PyObject* type = PyErr_NewExceptionWithDoc(fmt::format("strand.{}", name).c_str(), doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.attr(name) = py::handle(type);
  return type;
}

// ---- Python values to TOML ----------------------------------------------------------------

// An int or a numpy integer (an ndarray's type has __index__ too, for its 0-d arrays).
bool is_integer(py::handle v) {
  return !py::isinstance<py::bool_>(v) && !py::isinstance<py::array>(v) && PyIndex_Check(v.ptr());
}
bool is_sequence(py::handle v) {
  return py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::isinstance<py::array>(v);
}

// Where a Python value comes from (what errors name) and the model's curve dimension, against
// which arrays of points are checked.
struct Input {
  std::string source;
  int dimension;
};

// The dimension of the model's curves: 3 when it declares curve.z.
int curve_dimension(const strand::Model& model) {
  strand::ConfigSpec spec;
  strand::declare_kernel_keys(spec);
  model.declare(spec);
  return spec.find("curve.z") ? 3 : 2;
}

[[noreturn]] void unsupported(const std::string& source, const std::string& key, py::handle v) {
  throw strand::InputError(
      fmt::format("{}: {}: a {} cannot be a config value (numbers, strings, booleans, "
                  "arrays of numbers, and tables)",
                  source, key, py::str(py::type::of(v).attr("__name__")).cast<std::string>()));
}

// A list or array of real numbers, every one finite, flattened: a curve's points (a key
// ending in "points") as an M x d array for the model's dimension d (or flat, d values a point,
// which the kernel's reader checks), becoming x0, y0, (z0,) x1, ...; any other array
// one-dimensional. Anything else is an
// InputError naming the key and the shape expected, never a silent reading as another curve.
std::vector<double> numbers(const Input& in, const std::string& key, py::handle v) {
  const py::array given = py::array::ensure(v);
  if (!given) unsupported(in.source, key, v);
  const char kind = given.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw strand::InputError(fmt::format("{}: {}: an array of dtype {}: must be real numbers", in.source, key,
                                         py::str(given.dtype()).cast<std::string>()));
  const bool points = key.ends_with("points");
  const int d = in.dimension;
  std::vector<std::string> shape;
  for (py::ssize_t i = 0; i < given.ndim(); ++i) shape.push_back(std::to_string(given.shape(i)));
  const std::string shown = fmt::format("({}{})", fmt::join(shape, ", "), shape.size() == 1 ? "," : "");
  if (points && (given.ndim() > 2 || (given.ndim() == 2 && given.shape(1) != d)))
    throw strand::InputError(
        fmt::format("{}: {}: an array of shape {}: this model's curves are {}-D, give an M x {} "
                    "array (one point {} a row) or {} values a point",
                    in.source, key, shown, d, d, d == 3 ? "x, y, z" : "x, y", d));
  if (!points && given.ndim() != 1)
    throw strand::InputError(
        fmt::format("{}: {}: an array of shape {}: must be one-dimensional", in.source, key, shown));
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(given);
  if (!a) unsupported(in.source, key, v);
  const std::vector<double> out(a.data(), a.data() + a.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      throw strand::InputError(
          fmt::format("{}: {}: value {} is {}: every value must be finite", in.source, key, i, out[i]));
  return out;
}

void put(toml::table& table, const std::string& name, py::handle v, const Input& in, const std::string& key);

toml::table table_of(const py::dict& d, const Input& in, const std::string& prefix) {
  toml::table t;
  for (auto [k, v] : d) {
    const auto name = py::str(k).cast<std::string>();
    put(t, name, v, in, prefix.empty() ? name : prefix + "." + name);
  }
  return t;
}

// An int as a 64-bit integer, or an InputError (N = 2**80 is bad input, not a RuntimeError).
std::int64_t integer(const std::string& source, const std::string& key, py::handle v) {
  try {
    return py::int_(py::reinterpret_borrow<py::object>(v)).cast<std::int64_t>();
  } catch (const py::cast_error&) {
    throw strand::InputError(
        fmt::format("{}: {} = {:.200}: an integer beyond 64 bits", source, key, py::str(v).cast<std::string>()));
  }
}

void put(toml::table& table, const std::string& name, py::handle v, const Input& in, const std::string& key) {
  const std::string& source = in.source;
  if (py::isinstance<py::bool_>(v)) {
    table.insert_or_assign(name, v.cast<bool>());
  } else if (is_integer(v)) {
    table.insert_or_assign(name, integer(source, key, v));
  } else if (py::isinstance<py::float_>(v)) {
    table.insert_or_assign(name, v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    table.insert_or_assign(name, v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    table.insert_or_assign(name, table_of(v.cast<py::dict>(), in, key));
  } else if (is_sequence(v) && py::len(v) > 0 && py::isinstance<py::dict>(v.cast<py::sequence>()[0])) {
    toml::array tables;  // [[name]] tables
    std::size_t i = 0;
    for (auto e : v.cast<py::sequence>()) {
      ++i;
      if (!py::isinstance<py::dict>(e)) unsupported(source, fmt::format("{}[{}]", key, i), e);
      tables.push_back(table_of(e.cast<py::dict>(), in, fmt::format("{}[{}]", key, i)));
    }
    table.insert_or_assign(name, std::move(tables));
  } else if (is_sequence(v)) {
    toml::array arr;
    for (double x : numbers(in, key, v)) arr.push_back(x);
    table.insert_or_assign(name, std::move(arr));
  } else {
    unsupported(source, key, v);
  }
}

// A number in TOML syntax: the shortest text that reads back to the same double.
std::string toml_real(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x < 0 ? "-inf" : "inf";
  std::string s = fmt::format("{}", x);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// A value in TOML syntax, for Config::set (the runner's --set section.key=value).
std::string toml_text(const std::string& key, py::handle v, int dimension) {
  const auto real = toml_real;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (is_integer(v)) return fmt::format("{}", integer("set", key, v));
  if (py::isinstance<py::float_>(v)) return real(v.cast<double>());
  if (py::isinstance<py::str>(v)) {  // a basic string on one line, escaped by toml++
    std::ostringstream out;
    out << toml::toml_formatter{toml::value<std::string>(v.cast<std::string>()),
                                toml::format_flags::allow_unicode_strings};
    return out.str();
  }
  if (is_sequence(v)) {
    std::string out = "[";
    for (double x : numbers({"set", dimension}, key, v)) out += (out.size() > 1 ? ", " : "") + real(x);
    return out + "]";
  }
  unsupported("set", key, v);
}

// config: None (the model's default experiment), a path, or a dict; then the set overrides.
strand::RunRequest make_request(const strand::PluginInfo& info, const py::object& config, const py::object& set,
                                int dimension) {
  strand::RunRequest request(info);
  if (py::isinstance<py::dict>(config))
    request.config(
        strand::Config::from_table(table_of(config.cast<py::dict>(), {"config dict", dimension}, ""), "config dict"));
  else if (!config.is_none())
    request.file(py::str(py::module_::import("os").attr("fspath")(config)).cast<std::string>());
  if (!set.is_none())
    for (auto [k, v] : set.cast<py::dict>()) {
      const auto key = py::str(k).cast<std::string>();
      request.set(key + "=" + toml_text(key, v, dimension));
    }
  return request;
}

// ---- arrays out ---------------------------------------------------------------------------

py::array_t<double> vector_array(const Eigen::ArrayXd& a) {
  py::array_t<double> out(a.size());
  std::copy(a.data(), a.data() + a.size(), out.mutable_data());
  return out;
}

// A 3 x N column-major matrix is N x 3 in row-major order: one point per row.
py::array_t<double> points_array(const Eigen::Matrix3Xd& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.cols()), py::ssize_t{3}});
  std::copy(m.data(), m.data() + m.size(), out.mutable_data());
  return out;
}

struct Curve {
  std::string name;
  bool closed = true;
  py::array_t<double> points;
  py::dict point_data, vectors;
};

py::list curves_of(const std::vector<strand::CurveGeometry>& geometry) {
  py::list out;
  for (const auto& g : geometry) {
    Curve c{g.name, g.closed, points_array(g.points), {}, {}};
    for (const auto& [name, values] : g.point_data) c.point_data[py::str(name)] = vector_array(values);
    for (const auto& [name, values] : g.vector_data) c.vectors[py::str(name)] = points_array(values);
    out.append(py::cast(std::move(c)));
  }
  return out;
}

// ---- the simulation -----------------------------------------------------------------------

class PySimulation {
 public:
  PySimulation(std::string model, const py::object& config, const py::object& set,
               const py::object& output = py::none())
      : model_name_(std::move(model)),
        info_(loader_.info(model_name_)),
        model_(std::make_unique<strand::LoadedModel>(loader_.create(model_name_))) {
    const strand::RunRequest request = make_request(info_, config, set, curve_dimension(**model_));
    source_ = request.source();
    strand::ResolvedConfig resolved = request.resolve(**model_);
    config_ = std::move(resolved.config);
    spec_ = std::move(resolved.spec);
    strand::Simulation sim(**model_, config_);  // configures the model: its errors surface here
    names_ = sim.diagnostic_names();
    columns_ = sim.diagnostic_columns();
    t_end_ = config_.real("time.t_end");
    state_ = (*model_)->initial_state();
    if (!output.is_none()) open_output(py::str(py::module_::import("os").attr("fspath")(output)).cast<std::string>());
  }

  // The runner's output folder, written as `runner -o dir` writes it (the same files, byte for
  // byte but the wall time in run.json): config.toml now; diagnostics.csv, the snapshots and
  // checkpoint.bin as run() goes; run.json after each run().
  void open_output(const std::filesystem::path& dir) {
    const strand::RunSettings rs = strand::RunSettings::from(config_);
    // Held while this Simulation writes there: a runner or another Simulation on it is refused.
    output_lock_ = std::make_unique<strand::FolderLock>(dir);
    // Without --overwrite's move-aside: a folder holding another run is refused, nothing to restore.
    [[maybe_unused]] const strand::PreviousRun none =
        strand::prepare_run_folder(dir, model_name_, strand::config_hash(config_), false);
    folder_ = std::make_unique<strand::OutputFolder>(dir, rs.output_format, rs.output_csv);
    folder_->set_run_info({model_name_, rs.n, rs.scheme, rs.dt, rs.adaptive});
    folder_->write_config(config_text());
    folder_->set_diagnostic_columns(columns_);
  }

  // Continues the run in a folder holding checkpoint.bin and config.toml (the runner's output
  // folder, or one written by checkpoint()).
  static std::unique_ptr<PySimulation> restart(const py::object& path) {
    const std::filesystem::path dir = py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
    std::string model;
    strand::Checkpoint c = strand::read_checkpoint(dir / "checkpoint.bin", model);
    auto sim = std::make_unique<PySimulation>(model, py::str((dir / "config.toml").string()), py::none());
    strand::Simulation(**sim->model_, sim->config_).check_restart(c);  // refuses another computation
    sim->t_ = c.t;
    sim->steps_ = c.step;
    sim->last_run_.t = c.t;  // what a checkpoint() before the next run() reports
    sim->last_run_.steps = c.step;
    sim->last_run_.rejected_steps = c.rejected_steps;
    sim->last_run_.rhs_evaluations = c.rhs_evaluations;
    sim->state_.data = c.state;
    sim->checkpoint_ = std::move(c);
    return sim;
  }

  void run(std::optional<double> until, std::optional<double> every, const py::object& callback) {
    if (stopped_) {
      PyErr_SetString(exceptions.error, fmt::format("the run stopped: {}", stop_message_).c_str());
      throw py::error_already_set();
    }
    if (event_) {
      PyErr_SetString(exceptions.error, fmt::format("the run ended: {}", event_->message).c_str());
      throw py::error_already_set();
    }
    if (running_.exchange(true)) {
      PyErr_SetString(exceptions.error, "this Simulation is already running");
      throw py::error_already_set();
    }
    struct Done {
      std::atomic<bool>& flag;
      ~Done() { flag = false; }
    } done{running_};

    if (until && !std::isfinite(*until))
      throw strand::InputError(fmt::format("run(until = {}): must be a finite time", *until));
    if (every && !(std::isfinite(*every) && *every > 0.0))
      throw strand::InputError(fmt::format("run(every = {}): must be a finite time > 0", *every));
    const double t_end = until.value_or(config_.real("time.t_end"));
    if (until && !(*until > t_)) {
      if (*until == t_) return;
      throw strand::InputError(fmt::format("run(until = {}): the simulation is already at t = {}", *until, t_));
    }
    if (!until && t_end <= t_) return;
    strand::RunRequest request(info_);
    request.config(config_).set(fmt::format("time.t_end={}", toml_real(t_end)),
                                until ? fmt::format("run(until = {})", *until) : std::string());
    if (every)
      request.set(fmt::format("output.diagnostics_every={}", toml_real(*every)),
                  fmt::format("run(every = {})", *every));
    // A fresh instance, configured once as in the runner.
    auto model = std::make_unique<strand::LoadedModel>(loader_.create(model_name_));
    strand::Config config = request.resolve(**model).config;
    strand::Simulation sim(**model, config);

    std::optional<py::error_already_set> raised;  // by the callback, or KeyboardInterrupt
    auto last_signal_check = std::chrono::steady_clock::now();
    strand::Observer obs;
    obs.diagnostics = [&](double t, const strand::State& u, const std::vector<double>& d) {
      rows_t_.push_back(t);
      rows_.push_back(d);
      if (folder_) folder_->add_diagnostics(t, d);
      if (callback.is_none() || raised) return;
      py::gil_scoped_acquire gil;
      try {
        py::dict diagnostics;
        for (std::size_t i = 0; i < d.size(); ++i) diagnostics[py::str(names_[i])] = d[i];
        callback(t, diagnostics, curves_of((*model)->geometry(u)));
      } catch (py::error_already_set& e) {
        raised.emplace(std::move(e));
      }
    };
    obs.checkpoint = [&](const strand::Checkpoint& c) {
      checkpoint_ = c;
      if (folder_) folder_->write_checkpoint(model_name_, c);
    };
    if (folder_)
      obs.snapshot = [&](double t, const strand::State& u) { folder_->write_snapshot(t, (*model)->geometry(u)); };
    obs.stop_requested = [&] {
      if (raised) return true;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_signal_check < std::chrono::milliseconds(20)) return false;
      last_signal_check = now;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) raised.emplace();  // fetches the KeyboardInterrupt
      return raised.has_value();
    };

    strand::RunResult result;
    {
      py::gil_scoped_release release;
      if (checkpoint_) {
        // The in-memory checkpoint continues this object's own run: between run() calls only
        // time.t_end and output.diagnostics_every (every) may change, neither of which changes
        // the steps, so its hash is carried over; anything else is still refused by resume.
        strand::Checkpoint c = *checkpoint_;
        if (c.config_hash == strand::config_hash(config_)) c.config_hash = strand::config_hash(config);
        result = sim.resume(c, obs);
      } else {
        result = sim.run(obs);
      }
    }
    config_ = std::move(config);
    model_ = std::move(model);
    t_ = result.t;
    steps_ = result.steps;
    state_ = std::move(result.last_good);
    last_run_ = result;  // its state moved out above
    if (folder_) folder_->write_run_json(source_, last_run_);
    if (raised) throw std::move(*raised);
    event_ = result.event;  // a physical end: run() returns normally, sim.event says which
    if (result.blew_up || result.failed) {
      stopped_ = true;
      stop_message_ = result.message;
      py::object e =
          py::reinterpret_borrow<py::object>(result.blew_up ? exceptions.blow_up : exceptions.failed)(result.message);
      e.attr("t") = result.t;
      e.attr("steps") = result.steps;
      e.attr("state") = state();
      e.attr("curves") = curves();
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(e.ptr())), e.ptr());
      throw py::error_already_set();
    }
  }

  // Writes dir/checkpoint.bin, dir/config.toml, dir/run.json (the last run()'s) and
  // dir/diagnostics.csv (and run.h5 with the config's output.format hdf5 or both; the rows of
  // this object): a folder that restart() and `runner --restart` continue.
  void checkpoint(const py::object& path) const {
    if (!checkpoint_)
      throw strand::InputError(
          "checkpoint: nothing to save before the first run() (a new Simulation with this config starts there)");
    if (stopped_) {
      // The scheme's history has moved past the last good state: there is no checkpoint of it.
      PyErr_SetString(exceptions.error, fmt::format("checkpoint: the run stopped: {}", stop_message_).c_str());
      throw py::error_already_set();
    }
    const std::filesystem::path dir = py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
    // In the config's output format, so that `runner --restart` continues run.h5 too.
    const strand::RunSettings rs = strand::RunSettings::from(config_);
    const strand::FolderLock lock(dir);  // refused while a runner (or another checkpoint()) writes there
    strand::OutputFolder folder(dir, rs.output_format, rs.output_csv);
    folder.set_run_info({model_name_, rs.n, rs.scheme, rs.dt, rs.adaptive});
    folder.write_config(config_text());
    folder.set_diagnostic_columns(columns_);
    for (std::size_t i = 0; i < rows_.size(); ++i) folder.add_diagnostics(rows_t_[i], rows_[i]);
    folder.write_run_json(source_, last_run_);
    strand::write_checkpoint(dir / "checkpoint.bin", model_name_, *checkpoint_);
  }

  py::array_t<double> state() const { return vector_array(state_.data); }
  py::dict fields() const {
    py::dict out;
    for (int f = 0; f < state_.field_count(); ++f)
      out[py::str(state_.layout().fields[static_cast<std::size_t>(f)])] = vector_array(state_.field(f));
    return out;
  }
  py::dict scalars() const {
    py::dict out;
    for (int s = 0; s < state_.scalar_count(); ++s)
      out[py::str(state_.layout().scalars[static_cast<std::size_t>(s)])] = state_.scalar(s);
    return out;
  }
  py::list curves() const { return curves_of((*model_)->geometry(state_)); }
  // One step: to t + dt (an adaptive run: to t + its last step, in one step or more); returns t.
  double step() {
    run(t_ + dt(), std::nullopt, py::none());
    return t_;
  }
  // time.dt, or an adaptive run's last accepted step.
  double dt() const {
    const strand::RunSettings rs = strand::RunSettings::from(config_);
    return rs.adaptive && checkpoint_ ? checkpoint_->dt : rs.dt;
  }
  // name -> the column over the rows so far, t first (as strand.load(folder).diagnostics).
  py::dict diagnostics() const {
    py::dict out;
    out["t"] =
        vector_array(Eigen::Map<const Eigen::ArrayXd>(rows_t_.data(), static_cast<Eigen::Index>(rows_t_.size())));
    for (std::size_t j = 0; j < names_.size(); ++j) {
      py::array_t<double> column(static_cast<py::ssize_t>(rows_.size()));
      for (std::size_t i = 0; i < rows_.size(); ++i) column.mutable_data()[i] = rows_[i][j];
      out[py::str(names_[j])] = column;
    }
    return out;
  }
  py::object config_dict() const { return py::module_::import("tomllib").attr("loads")(config_text()); }
  std::string repr() const {
    const strand::RunSettings rs = strand::RunSettings::from(config_);
    return fmt::format(
        "<strand.Simulation {}: N = {}, {} dt = {:g}{}, t = {:g} of {:g} after {} steps, {} "
        "diagnostics rows{}{}>",
        model_name_, rs.n, rs.scheme, dt(), rs.adaptive ? " (adaptive)" : "", t_, t_end_, steps_, rows_.size(),
        folder_ ? ", output " + folder_->dir().string() : std::string(),
        stopped_ ? ", stopped: " + stop_message_ : std::string());
  }
  std::vector<std::string> diagnostic_names() const {
    std::vector<std::string> out{"t"};
    out.insert(out.end(), names_.begin(), names_.end());
    return out;
  }
  std::string config_text() const { return strand::config_header(model_name_, source_) + config_.to_toml(&spec_); }
  // The eigenvalues of the model's stiff symbol (model.hpp) at the current state, per block and
  // Fourier mode k = 0 .. N/2: what the IMEX scheme's implicit part sees, times dt.
  py::list stiff_spectrum() const {
    auto model = std::make_unique<strand::LoadedModel>(loader_.create(model_name_));
    strand::Simulation sim(**model, config_);  // configures the model on its grid
    const int modes = static_cast<int>(state_.size() / 2 + 1);
    strand::State projected = state_;  // a symbol may follow the last projected state (model.hpp)
    (*model)->project(projected);
    const auto symbols = strand::stiff_symbols(**model, sim.grid(), projected);
    py::list out;
    const auto blocks = (*model)->stiff_blocks();
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const auto m = static_cast<Eigen::Index>(blocks[b].fields.size());
      py::array_t<std::complex<double>> eig({static_cast<py::ssize_t>(modes), static_cast<py::ssize_t>(m)});
      auto e = eig.mutable_unchecked<2>();
      for (int k = 0; k < modes; ++k) {
        const strand::StiffMatrix& a = symbols[b][static_cast<std::size_t>(k)];
        const Eigen::VectorXcd values =
            Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(a.topLeftCorner(m, m)).eigenvalues();
        for (Eigen::Index i = 0; i < m; ++i) e(k, i) = values[i];
      }
      out.append(eig);
    }
    return out;
  }
  const std::string& model() const { return model_name_; }
  double t() const { return t_; }
  py::object event() const {
    if (!event_) return py::none();
    py::dict d;
    d["name"] = event_->name;
    d["message"] = event_->message;
    d["t"] = t_;
    return d;
  }
  long steps() const { return steps_; }

 private:
  strand::PluginLoader loader_;
  std::string model_name_;
  strand::PluginInfo info_;
  std::string source_;                          // what run.json names as the config (RunRequest::source)
  std::unique_ptr<strand::LoadedModel> model_;  // the last run's (the geometry of the state)
  strand::Config config_;                       // validated; time.t_end and output.diagnostics_every of the last run
  strand::ConfigSpec spec_;
  std::vector<std::string> names_;
  std::vector<strand::Diagnostic> columns_;  // the declared ones: their meanings and units go into run.h5
  strand::State state_;
  double t_ = 0.0;
  long steps_ = 0;
  double t_end_ = 0.0;  // the config's time.t_end (run() without until runs to it)
  std::optional<strand::Checkpoint> checkpoint_;
  strand::RunResult last_run_;  // of the last run(): what checkpoint()'s run.json reports
  std::vector<double> rows_t_;
  std::vector<std::vector<double>> rows_;
  std::unique_ptr<strand::FolderLock> output_lock_;  // Simulation(..., output=dir): held for its life
  std::unique_ptr<strand::OutputFolder> folder_;     // Simulation(..., output=dir)
  bool stopped_ = false;
  std::string stop_message_;
  std::optional<strand::StopEvent> event_;
  std::atomic<bool> running_ = false;
};

}  // namespace

PYBIND11_MODULE(_strand, m) {
  m.doc() =
      "strand: curvature-driven curves and filaments without the stiffness of curvature (Hou, Klapper & Si "
      "1998), driven from Python. The runs are the kernel's and the plugins' (the runner's), with numpy arrays "
      "in and out.";
  m.attr("__version__") = strand::version;

  const py::handle runtime_error(PyExc_RuntimeError), value_error(PyExc_ValueError);
  exceptions.error = new_exception(m, "Error", runtime_error, "Base of strand's errors.");
  exceptions.config = new_exception(m, "ConfigError", py::make_tuple(py::handle(exceptions.error), value_error),
                                    "Bad input: a config key, a formula, a value (the runner's exit code 2).");
  exceptions.plugin =
      new_exception(m, "PluginError", py::handle(exceptions.error), "A model plugin could not be loaded (exit 4).");
  exceptions.blow_up = new_exception(
      m, "BlowUp", py::handle(exceptions.error),
      "The run blew up (a numerical failure; exit 3). Attributes: t, steps, state and curves of the last good state.");
  exceptions.failed = new_exception(m, "RunFailed", py::handle(exceptions.error),
                                    "The run failed for a reason that is not numerical: an error in a model, a solver "
                                    "that did not converge (exit 5). Attributes as BlowUp.");
  // The same mapping and messages as the runner's main().
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const strand::InputError& e) {
      PyErr_SetString(exceptions.config, e.what());
    } catch (const strand::PluginError& e) {
      PyErr_SetString(exceptions.plugin, e.what());
    } catch (const strand::SolverError& e) {
      PyErr_SetString(exceptions.failed, e.what());
    } catch (const std::logic_error& e) {
      PyErr_SetString(exceptions.failed,
                      fmt::format("internal error (a bug in a model or the kernel): {}", e.what()).c_str());
    } catch (const py::error_already_set&) {
      throw;  // a Python exception already (the callback's, KeyboardInterrupt): passed on as it is
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::exception& e) {
      // Anything else the kernel throws (an output file that cannot be written, bad_alloc) is
      // still a strand.Error: the runner's exit code 1.
      PyErr_SetString(exceptions.error, e.what());
    }
  });

  m.def(
      "models", [] { return strand::PluginLoader().available(); },
      "The names of the model plugins found (STRAND_PLUGIN_PATH, then beside the kernel, then the install prefix).");
  m.def(
      "summary", [](const std::string& model) { return strand::PluginLoader().info(model).summary; }, py::arg("model"),
      "The model's one-line summary.");
  m.def(
      "default_config",
      [](const std::string& model) {
        return py::module_::import("tomllib").attr("loads")(strand::PluginLoader().info(model).default_toml);
      },
      py::arg("model"), "The model's default experiment (what runs without a config) as a dict.");

  py::class_<Curve>(m, "Curve", "One curve of a state: points (N x 3), its intrinsic fields and vectors.")
      .def_readonly("name", &Curve::name)
      .def_readonly("closed", &Curve::closed)
      .def_readonly("points", &Curve::points, "N x 3 (z = 0 for a plane curve)")
      .def_readonly("point_data", &Curve::point_data, "name -> N values (kappa, ...)")
      .def_readonly("vectors", &Curve::vectors, "name -> N x 3 (the frame vectors N1, N2, ...)")
      .def("__repr__", [](const Curve& c) {
        return fmt::format("<strand.Curve {} of {} points, point_data {}>", c.name, c.points.shape(0),
                           py::str(py::list(c.point_data.attr("keys")())).cast<std::string>());
      });

  py::class_<PySimulation>(m, "Simulation",
                           "A run of one model. config: None (the model's default experiment), a TOML file, or a "
                           "dict of sections (a curve's points may be an M x d array: {'curve': {'points': X}}); "
                           "set: overrides {'section.key': value}, as the runner's --set; output: a folder that "
                           "run() writes as the runner's --output (config.toml, run.json, diagnostics.csv, the "
                           "snapshots at output.every, checkpoint.bin).")
      .def(py::init<std::string, const py::object&, const py::object&, const py::object&>(), py::arg("model"),
           py::arg("config") = py::none(), py::arg("set") = py::none(), py::arg("output") = py::none())
      .def_static("restart", &PySimulation::restart, py::arg("path"),
                  "Continues the run saved in a folder (checkpoint(), or the runner's output folder).")
      .def("run", &PySimulation::run, py::arg("until") = py::none(), py::arg("every") = py::none(),
           py::arg("callback") = py::none(),
           "Advances to time `until` (default time.t_end; the first step at or after it), with a diagnostics row every "
           "`every` (default "
           "output.diagnostics_every), calling callback(t, diagnostics, curves) at each row (curves: strand.Curve "
           "per filament). Raises BlowUp or RunFailed with the last good state; an exception in the callback or a "
           "KeyboardInterrupt stops the run after the current step (the state reached is kept: run() continues "
           "it) and propagates.")
      .def("checkpoint", &PySimulation::checkpoint, py::arg("path"),
           "Writes checkpoint.bin, config.toml, run.json and diagnostics.csv into the folder `path`.")
      .def("step", &PySimulation::step,
           "One step of dt (an adaptive run: to t + its last step); returns the new t. A diagnostics row is "
           "recorded at it.")
      .def("__repr__", &PySimulation::repr)
      .def_property_readonly("model", &PySimulation::model)
      .def_property_readonly("t", &PySimulation::t, "time reached")
      .def_property_readonly("event", &PySimulation::event,
                             "None, or the model's physical stop event that ended the last run(): {'name', 'message', "
                             "'t'} (the pair's filaments meeting); run() then returns normally and cannot continue")
      .def_property_readonly("dt", &PySimulation::dt, "time.dt (an adaptive run: its last accepted step)")
      .def_property_readonly("steps", &PySimulation::steps, "steps taken from t = 0")
      .def_property_readonly("state", &PySimulation::state,
                             "the state vector: every field (N values each), then the scalars")
      .def_property_readonly("fields", &PySimulation::fields, "the state's fields, name -> N values")
      .def_property_readonly("scalars", &PySimulation::scalars, "the state's scalars, name -> value")
      .def_property_readonly("curves", &PySimulation::curves, "the state's curves (strand.Curve)")
      .def_property_readonly("diagnostics", &PySimulation::diagnostics,
                             "the diagnostics rows so far: name -> 1-D array, t first, then diagnostic_names[1:]")
      .def_property_readonly("diagnostic_names", &PySimulation::diagnostic_names, "t, then the model's diagnostics")
      .def_property_readonly("config", &PySimulation::config_dict,
                             "the resolved configuration as a dict (sections of keys)")
      .def_property_readonly("config_toml", &PySimulation::config_text,
                             "the resolved configuration as TOML text, every key documented (config.toml)")
      .def("stiff_spectrum", &PySimulation::stiff_spectrum,
           "The eigenvalues of the model's stiff linear part at the current state: one complex array (N/2 + 1) x m "
           "per stiff block (m fields), row k the Fourier mode k. Empty for a formulation without one.");

  m.def(
      "schemes",
      [] {
        py::list out;
        for (const strand::ImexScheme& s : strand::schemes()) {
          py::dict d;
          d["name"] = std::string(s.name);
          d["order"] = s.order;
          d["source"] = std::string(s.source);
          if (s.multistep()) {
            const auto n = static_cast<std::size_t>(s.steps + 1);
            d["kind"] = "multistep";
            d["a"] = std::vector<double>(s.a.begin(), s.a.begin() + n);
            d["b"] = std::vector<double>(s.b.begin(), s.b.begin() + n);
            d["c"] = std::vector<double>(s.c.begin(), s.c.begin() + n);
          } else if (s.additive_rk()) {
            const auto n = static_cast<std::size_t>(s.ark->stages);
            auto rows = [n](const auto& table) {
              std::vector<std::vector<double>> r;
              for (std::size_t i = 0; i < n; ++i) r.emplace_back(table[i].begin(), table[i].begin() + n);
              return r;
            };
            d["kind"] = "additive_rk";
            d["ae"] = rows(s.ark->ae);
            d["ai"] = rows(s.ark->ai);
            d["b"] = std::vector<double>(s.ark->b.begin(), s.ark->b.begin() + n);
            // The explicit part's weights (b but for the ARS pairs).
            d["be"] = std::vector<double>(s.ark->explicit_b().begin(), s.ark->explicit_b().begin() + n);
            d["c"] = std::vector<double>(s.ark->c.begin(), s.ark->c.begin() + n);
          } else {
            d["kind"] = "explicit_rk";
          }
          out.append(d);
        }
        return out;
      },
      "The kernel's time-stepping schemes (kernel/include/strand/time/scheme.hpp) as dicts: name, order, source, kind "
      "('multistep': a, b, c of sum a_j u^{n+1-j} = dt sum b_j f^{n+1-j} + dt sum c_j A u^{n+1-j}; "
      "'additive_rk': the explicit and implicit tables ae, ai, weights b (implicit) and be (explicit), nodes c; "
      "'explicit_rk': classical rk4).");
}

// The compiled part of the `rendezvous` Python module (docs/python.md): scenarios
// (rendezvous::io), one run through rendezvous::run_simulation, batches through
// rendezvous::run_simulations and sweeps through rendezvous::run_sweep (whole, or
// in sweep-submit's shards and merge for an executor such as a dask Client). Every
// simulation runs with the GIL released. The public API is the pure-Python package
// python/rendezvous/, which wraps what is bound here.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "rendezvous/control/bearing_references.hpp"
#include "rendezvous/control/control_law.hpp"
#include "rendezvous/control/law_registry.hpp"
#include "rendezvous/error.hpp"
#include "rendezvous/io/run_output.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sim/engine.hpp"
#include "rendezvous/sweep/slurm.hpp"
#include "rendezvous/sweep/sweep.hpp"

namespace py = pybind11;

namespace rendezvous::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------
// Progress: a Python callable called from the simulating thread, with the GIL
// taken for the call only and at most every `interval` seconds of wall time.
// An exception raised by the callable (KeyboardInterrupt included) is kept and
// raised again once the simulation has returned; sweeps also stop taking runs.
// ---------------------------------------------------------------------------
class ProgressRelay {
 public:
  explicit ProgressRelay(py::object callback, double interval = 0.1)
      : callback_(std::move(callback)), interval_(interval) {}
  ProgressRelay(const ProgressRelay&) = delete;
  ProgressRelay& operator=(const ProgressRelay&) = delete;

  bool enabled() const { return !callback_.is_none(); }

  /// Calls the callable with (done, total) unless the last call was less than
  /// `interval` ago; `last` forces the call. Thread-safe.
  void report(double done, double total, bool last = false) {
    if (!enabled() || failed_.load()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (!last && called_ && now - last_call_ < std::chrono::duration<double>(interval_)) return;
    called_ = true;
    last_call_ = now;
    py::gil_scoped_acquire gil;
    try {
      callback_(done, total);
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    } catch (py::error_already_set& e) {
      error_.emplace(std::move(e));
      failed_.store(true);
    }
  }

  const std::atomic<bool>& failed() const { return failed_; }

  /// With the GIL held: raises what the callable raised, if anything.
  void rethrow() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
  }

 private:
  py::object callback_;
  double interval_;
  std::mutex mutex_;
  bool called_ = false;
  std::chrono::steady_clock::time_point last_call_{};
  std::optional<py::error_already_set> error_;
  std::atomic<bool> failed_{false};
};

// ---------------------------------------------------------------------------
// Packing: the engine's samples and summaries into numpy arrays, one pass each,
// no further copies. Entries a robot's model does not have (a shorter input or
// parameter vector in a mixed team, heading/v/omega of a non-unicycle) are NaN,
// as robots.csv leaves them empty.
// ---------------------------------------------------------------------------

/// (n,) array of get(k).
template <typename T, typename Get>
py::array_t<T> column(py::ssize_t n, Get get) {
  py::array_t<T> a(n);
  auto w = a.template mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < n; ++k) w(k) = static_cast<T>(get(k));
  return a;
}

/// (n, m) array of get(k, i).
template <typename Get>
py::array_t<double> matrix(py::ssize_t n, py::ssize_t m, Get get) {
  py::array_t<double> a({n, m});
  auto w = a.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k)
    for (py::ssize_t i = 0; i < m; ++i) w(k, i) = get(k, i);
  return a;
}

/// (n, m, width) array of the vectors get(k, i), NaN past each vector's size.
template <typename Get>
py::array_t<double> vectors(py::ssize_t n, py::ssize_t m, py::ssize_t width, Get get) {
  py::array_t<double> a({n, m, width});
  auto w = a.mutable_unchecked<3>();
  for (py::ssize_t k = 0; k < n; ++k)
    for (py::ssize_t i = 0; i < m; ++i) {
      const Eigen::VectorXd& v = get(k, i);
      for (py::ssize_t c = 0; c < width; ++c) w(k, i, c) = c < v.size() ? v[c] : kNaN;
    }
  return a;
}

py::dict pack_samples(const Scenario& sc, const RunResult& r) {
  const py::ssize_t T = static_cast<py::ssize_t>(r.samples.size());
  const py::ssize_t N = static_cast<py::ssize_t>(sc.setup.robots.size());
  py::ssize_t d = 0, U = 0, P = 0, S = 0;
  for (const RobotSetup& rb : sc.setup.robots) {
    d = std::max<py::ssize_t>(d, rb.model->num_dofs());
    U = std::max<py::ssize_t>(U, rb.model->num_inputs());
    P = std::max<py::ssize_t>(P, rb.model->num_params());
    S = std::max<py::ssize_t>(S, rb.model->num_states());
  }
  const auto at = [&](py::ssize_t k) -> const TeamSample& {
    return r.samples[static_cast<std::size_t>(k)];
  };
  const auto robot = [&](py::ssize_t k, py::ssize_t i) -> const RobotSample& {
    return at(k).robots[static_cast<std::size_t>(i)];
  };
  py::dict out;
  out["t"] = column<double>(T, [&](auto k) { return at(k).t; });
  out["total_distance"] = column<double>(T, [&](auto k) { return at(k).total_distance; });
  out["rendezvous_flag"] = column<bool>(T, [&](auto k) { return at(k).rendezvous; });
  out["active_edges"] = column<std::int32_t>(T, [&](auto k) { return at(k).active_edges; });
  out["spread"] = column<double>(T, [&](auto k) { return at(k).spread; });
  out["V"] = column<double>(T, [&](auto k) { return at(k).V.total; });
  out["V_distance"] = column<double>(T, [&](auto k) { return at(k).V.distance; });
  out["V_kinetic"] = column<double>(T, [&](auto k) { return at(k).V.kinetic; });
  out["V_estimation"] = column<double>(T, [&](auto k) { return at(k).V.estimation; });
  out["V_dot"] = column<double>(T, [&](auto k) { return at(k).V_dot; });
  out["min_clearance"] = column<double>(T, [&](auto k) { return at(k).min_clearance.value_or(kNaN); });
  out["q"] = vectors(
      T, N, d, [&](auto k, auto i) -> const auto& { return robot(k, i).q; });
  out["qd"] = vectors(
      T, N, d, [&](auto k, auto i) -> const auto& { return robot(k, i).qd; });
  out["tau"] = vectors(
      T, N, d, [&](auto k, auto i) -> const auto& { return robot(k, i).tau; });
  out["u"] = vectors(
      T, N, U, [&](auto k, auto i) -> const auto& { return robot(k, i).u; });
  out["theta_hat"] = vectors(
      T, N, P, [&](auto k, auto i) -> const auto& { return robot(k, i).theta_hat; });
  out["x"] = vectors(
      T, N, S, [&](auto k, auto i) -> const auto& { return robot(k, i).x; });
  out["speed"] = matrix(T, N, [&](auto k, auto i) { return robot(k, i).speed; });
  out["heading"] = matrix(T, N, [&](auto k, auto i) { return robot(k, i).heading.value_or(kNaN); });
  out["v"] = matrix(T, N, [&](auto k, auto i) { return robot(k, i).v.value_or(kNaN); });
  out["omega"] = matrix(T, N, [&](auto k, auto i) { return robot(k, i).omega.value_or(kNaN); });
  return out;
}

/// Per-run summaries as columns; per-robot fields are (runs, robots), NaN past a
/// run's team size.
py::dict pack_summaries(const std::vector<RunSummary>& sums) {
  const py::ssize_t B = static_cast<py::ssize_t>(sums.size());
  py::ssize_t N = 0;
  for (const RunSummary& s : sums)
    N = std::max<py::ssize_t>(N, static_cast<py::ssize_t>(s.peak_speed.size()));
  const auto at = [&](py::ssize_t b) -> const RunSummary& { return sums[static_cast<std::size_t>(b)]; };
  const auto per_robot = [&](const std::vector<double>& v, py::ssize_t i) {
    return static_cast<std::size_t>(i) < v.size() ? v[static_cast<std::size_t>(i)] : kNaN;
  };
  py::list status, message;
  for (const RunSummary& s : sums) {
    status.append(to_string(s.status));
    message.append(s.message);
  }
  py::dict out;
  out["status"] = status;
  out["message"] = message;
  out["rendezvous_reached"] = column<bool>(B, [&](auto b) { return at(b).rendezvous_reached; });
  out["rendezvous_at_end"] = column<bool>(B, [&](auto b) { return at(b).rendezvous_at_end; });
  out["rendezvous_time"] =
      column<double>(B, [&](auto b) { return at(b).rendezvous_time.value_or(kNaN); });
  out["end_time"] = column<double>(B, [&](auto b) { return at(b).end_time; });
  out["final_total_distance"] = column<double>(B, [&](auto b) { return at(b).final_total_distance; });
  out["final_spread"] = column<double>(B, [&](auto b) { return at(b).final_spread; });
  out["steps"] = column<std::int64_t>(B, [&](auto b) { return at(b).steps; });
  out["wall_time"] = column<double>(B, [&](auto b) { return at(b).wall_time_s; });
  out["peak_speed"] = matrix(B, N, [&](auto b, auto i) { return per_robot(at(b).peak_speed, i); });
  out["max_theta_hat_norm"] =
      matrix(B, N, [&](auto b, auto i) { return per_robot(at(b).max_theta_hat_norm, i); });
  out["control_effort"] = column<double>(B, [&](auto b) { return at(b).control_effort.value_or(kNaN); });
  return out;
}

/// The rows of a sweep's runs.csv as columns (docs/sweep.md names them).
py::dict pack_rows(const std::vector<std::string>& keys, const std::vector<RunRow>& rows) {
  const py::ssize_t B = static_cast<py::ssize_t>(rows.size());
  const auto at = [&](py::ssize_t b) -> const RunRow& { return rows[static_cast<std::size_t>(b)]; };
  py::dict out;
  out["run_id"] = column<std::int64_t>(B, [&](auto b) { return at(b).run_id; });
  out["point"] = column<std::int64_t>(B, [&](auto b) { return at(b).point; });
  out["replicate"] = column<std::int64_t>(B, [&](auto b) { return at(b).replicate; });
  out["seed"] = column<std::uint64_t>(B, [&](auto b) { return at(b).seed; });
  for (std::size_t k = 0; k < keys.size(); ++k) {
    py::list values;
    for (const RunRow& r : rows) values.append(r.values[k]);
    out[py::str(keys[k])] = values;
  }
  py::list status, overrides;
  for (const RunRow& r : rows) {
    status.append(r.status);
    overrides.append(r.overrides);
  }
  out["status"] = status;
  out["success"] = column<bool>(B, [&](auto b) { return at(b).success; });
  out["rendezvous_reached"] = column<bool>(B, [&](auto b) { return at(b).rendezvous_reached; });
  out["rendezvous_time"] =
      column<double>(B, [&](auto b) { return at(b).rendezvous_time.value_or(kNaN); });
  out["final_spread"] = column<double>(B, [&](auto b) { return at(b).final_spread; });
  out["final_total_distance"] = column<double>(B, [&](auto b) { return at(b).final_total_distance; });
  out["peak_head_speed"] = column<double>(B, [&](auto b) { return at(b).peak_head_speed; });
  out["peak_linear_speed"] = column<double>(B, [&](auto b) { return at(b).peak_linear_speed; });
  out["peak_angular_speed"] = column<double>(B, [&](auto b) { return at(b).peak_angular_speed; });
  out["max_theta_hat_norm"] = column<double>(B, [&](auto b) { return at(b).max_theta_hat_norm; });
  out["control_effort"] = column<double>(B, [&](auto b) { return at(b).control_effort.value_or(kNaN); });
  out["sensing_disconnected"] = column<bool>(B, [&](auto b) { return at(b).sensing_disconnected; });
  out["collisions"] = column<std::int64_t>(B, [&](auto b) { return at(b).collisions; });
  out["first_collision_time"] =
      column<double>(B, [&](auto b) { return at(b).first_collision_time.value_or(kNaN); });
  out["contact_time"] = column<double>(B, [&](auto b) { return at(b).contact_time; });
  out["min_clearance"] = column<double>(B, [&](auto b) { return at(b).min_clearance.value_or(kNaN); });
  out["safety_interventions"] =
      column<std::int64_t>(B, [&](auto b) { return at(b).safety_interventions; });
  out["safety_infeasible"] = column<std::int64_t>(B, [&](auto b) { return at(b).safety_infeasible; });
  out["end_time"] = column<double>(B, [&](auto b) { return at(b).end_time; });
  out["wall_time"] = column<double>(B, [&](auto b) { return at(b).wall_time; });
  out["overrides"] = overrides;
  return out;
}

EngineOptions engine_options(const std::string& engine, int threads) {
  EngineOptions o;
  o.kind = engine_kind_from_string(engine);
  require(threads >= 1, "threads: must be >= 1, got ", threads);
  o.threads = threads;
  return o;
}

// ---------------------------------------------------------------------------
// A Python callable as a ControlLaw. It is called as law(obs) with an
// Observation, which holds copies of Problem 1's information only (own state,
// own theta_hat, per neighbour a_ij, g_ij, gd_ij, and the references (5) derived
// from them) and the robot's own regressor; it returns (tau, theta_hat_dot).
// There is no path from an Observation to a true parameter or to another robot.
// ---------------------------------------------------------------------------
py::array_t<double> to_numpy(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

Eigen::VectorXd from_numpy(const py::handle& h, const char* what, const std::string& law) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  } catch (const py::error_already_set&) {
  }
  require(a && a.ndim() == 1, "control law '", law, "': ", what, " must be a 1-D sequence of numbers");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
}

/// Held as Eigen copies; each attribute becomes a numpy array only when the law reads
/// it, so a law pays for what it looks at (bench/python_targets.py, target (b)).
struct Observation {
  std::shared_ptr<const RobotStructure> structure;  // the regressor only (no parameter accessor)
  int robot = 0;
  Eigen::VectorXd x, theta_hat, qd_r, qdd_r, s;
  std::vector<NeighbourMeasurement> neighbours;  // copies: a_ij, g_ij, gd_ij
  int active_bearings = 0;
};

class PythonLaw final : public ControlLaw {
 public:
  PythonLaw(std::shared_ptr<const RobotStructure> structure, py::object fn, std::string name, int robot)
      : ControlLaw(structure),
        structure_(std::move(structure)),
        fn_(std::move(fn)),
        name_(std::move(name)),
        robot_(robot) {}
  ~PythonLaw() override {
    py::gil_scoped_acquire gil;
    fn_ = py::object();
  }

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>& x,
                              std::span<const NeighbourMeasurement> nbs,
                              const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const override {
    BearingReferences r =
        bearing_references(*structure_, x, nbs, theta_hat, "control law '" + name_ + "'");
    ControllerOutput out;
    {
      py::gil_scoped_acquire gil;
      auto obs = std::make_shared<Observation>();
      obs->structure = structure_;
      obs->robot = robot_;
      obs->x = x;
      obs->theta_hat = theta_hat;
      obs->qd_r = r.qd_r;
      obs->qdd_r = r.qdd_r;
      obs->s = r.s;
      obs->active_bearings = r.active_bearings;
      obs->neighbours.assign(nbs.begin(), nbs.end());
      const py::object ret = fn_(obs);
      const py::tuple t = py::isinstance<py::tuple>(ret) ? ret.cast<py::tuple>() : py::tuple();
      require(t.size() == 2, "control law '", name_, "': must return (tau, theta_hat_dot), got ",
              std::string(py::str(ret.get_type())));
      out.tau = from_numpy(t[0], "tau", name_);
      out.theta_hat_dot = from_numpy(t[1], "theta_hat_dot", name_);
    }
    out.qd_r = std::move(r.qd_r);
    out.qdd_r = std::move(r.qdd_r);
    out.s = std::move(r.s);
    out.active_bearings = r.active_bearings;
    return out;
  }
  std::string do_name() const override { return name_; }

  std::shared_ptr<const RobotStructure> structure_;
  py::object fn_;
  std::string name_;
  int robot_;
};

/// One finished run: the scenario it ran and what the engine returned. The
/// arrays are packed from it once (by the Python Result); save() writes the same
/// files as `rendezvous run`.
struct RunHandle {
  std::shared_ptr<const Scenario> scenario;
  RunResult result;
  std::vector<std::string> laws;  ///< the law each robot ran
};

/// laws: None, or one entry per robot: None (the adaptive law) or (callable, name).
std::shared_ptr<RunHandle> run(std::shared_ptr<Scenario> scenario, const std::string& engine,
                               int threads, bool record, py::object progress, py::object laws) {
  const EngineOptions options = engine_options(engine, threads);
  SimulationSetup setup = scenario->setup;
  setup.output.record = record;
  if (!laws.is_none()) {
    const py::list list = laws.cast<py::list>();
    require(list.size() == setup.robots.size(), "law: expected one entry per robot (",
            setup.robots.size(), "), got ", list.size());
    for (std::size_t i = 0; i < setup.robots.size(); ++i) {
      if (list[i].is_none()) continue;
      const py::tuple entry = list[i].cast<py::tuple>();
      setup.robots[i].law =
          std::make_shared<PythonLaw>(setup.robots[i].model, entry[0], entry[1].cast<std::string>(),
                                      static_cast<int>(i));
    }
  }
  ProgressRelay relay(std::move(progress));
  Simulator::Progress cb;
  if (relay.enabled()) cb = [&relay](double t, double duration) { relay.report(t, duration); };
  auto handle = std::make_shared<RunHandle>();
  handle->scenario = scenario;
  for (const RobotSetup& r : setup.robots) handle->laws.push_back(r.law ? r.law->name() : "adaptive");
  {
    py::gil_scoped_release nogil;
    handle->result = run_simulation(setup, options, cb);
  }
  relay.rethrow();
  relay.report(handle->result.summary.end_time, setup.stop.duration, true);
  relay.rethrow();
  return handle;
}

/// run_simulations over `scenarios` in chunks: `threads` workers take the next
/// chunk in turn (each chunk one run_simulations call on one thread), and progress
/// is reported after every chunk. The summaries do not depend on threads or chunk.
py::dict run_batch(const py::list& scenarios, const std::string& engine, int threads, int chunk,
                   py::object progress) {
  EngineOptions options = engine_options(engine, 1);
  require(chunk >= 1, "chunk: must be >= 1, got ", chunk);
  require(threads >= 1, "threads: must be >= 1, got ", threads);
  std::vector<SimulationSetup> setups;
  setups.reserve(scenarios.size());
  for (const py::handle& sc : scenarios) setups.push_back(sc.cast<const Scenario&>().setup);
  const std::size_t n = setups.size();
  const std::size_t c = static_cast<std::size_t>(chunk);
  const std::size_t num_chunks = (n + c - 1) / c;
  std::vector<RunSummary> sums(n);
  ProgressRelay relay(std::move(progress));
  std::exception_ptr error;
  {
    py::gil_scoped_release nogil;
    std::atomic<std::size_t> next{0}, done{0};
    std::mutex error_mutex;
    const auto worker = [&] {
      for (;;) {
        const std::size_t k = next.fetch_add(1);
        if (k >= num_chunks || relay.failed().load()) return;
        {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (error) return;
        }
        const std::size_t begin = k * c, end = std::min(n, begin + c);
        try {
          const std::vector<RunSummary> part =
              run_simulations(std::span<const SimulationSetup>(setups.data() + begin, end - begin),
                              options);
          std::copy(part.begin(), part.end(), sums.begin() + static_cast<std::ptrdiff_t>(begin));
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
          return;
        }
        const std::size_t d = done.fetch_add(end - begin) + (end - begin);
        relay.report(static_cast<double>(d), static_cast<double>(n), d == n);
      }
    };
    const int workers = static_cast<int>(
        std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(num_chunks, 1)));
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(worker);
    worker();
    for (std::thread& th : pool) th.join();
  }
  if (error) std::rethrow_exception(error);
  relay.rethrow();
  return pack_summaries(sums);
}

SweepSpec sweep_spec_of(const std::string& path, const std::string& text,
                        const std::vector<std::string>& overrides) {
  return text.empty() ? load_sweep(path, overrides) : parse_sweep_text(text, overrides, path);
}

/// The counts of a sweep's (or a shard's) outcome.
py::dict outcome_counts(const SweepOutcome& outcome) {
  py::dict out;
  out["total"] = outcome.total;
  out["done"] = outcome.done;
  out["ran"] = outcome.ran;
  out["complete"] = outcome.complete;
  out["wall_time_s"] = outcome.wall_time_s;
  return out;
}

/// What sweep() and sweep_merge() return: the rows of dir/runs.csv in run_id order
/// as columns, and the outcome's counts.
py::dict sweep_result(const SweepOutcome& outcome, const std::string& dir) {
  std::vector<RunRow> rows;
  std::vector<std::string> keys;
  {
    py::gil_scoped_release nogil;
    rows = read_sweep_rows(dir, &keys);
  }
  std::sort(rows.begin(), rows.end(),
            [](const RunRow& a, const RunRow& b) { return a.run_id < b.run_id; });
  py::dict out = outcome_counts(outcome);
  out["columns"] = pack_rows(keys, rows);
  out["grid_keys"] = keys;
  out["summary_table"] = summary_table(keys, outcome.summary);
  return out;
}

/// run_sweep of `spec` into out_dir (shard index/count of it: the --shard of
/// `rendezvous sweep`), with the progress relay and stop of the Python caller.
SweepOutcome run_sweep_relayed(const SweepSpec& spec, const std::string& out_dir, Shard shard,
                               int threads, bool resume, long max_runs, bool reference_only,
                               py::object progress) {
  ProgressRelay relay(std::move(progress));
  SweepOptions options;
  options.out_dir = out_dir;
  options.shard = shard;
  options.threads = threads;
  options.resume = resume;
  options.max_runs = max_runs;
  options.engine = reference_only ? EngineKind::kReference : EngineKind::kAuto;
  options.stop = &relay.failed();
  if (relay.enabled())
    options.progress = [&relay](long done, long total) {
      relay.report(static_cast<double>(done), static_cast<double>(total), done == total);
    };
  SweepOutcome outcome;
  {
    py::gil_scoped_release nogil;
    outcome = run_sweep(spec, options);
  }
  relay.rethrow();
  return outcome;
}

py::dict sweep(const std::string& path, const std::string& text,
               const std::vector<std::string>& overrides, const std::string& out_dir, int threads,
               bool resume, long max_runs, bool reference_only, py::object progress) {
  const SweepSpec spec = sweep_spec_of(path, text, overrides);
  const SweepOutcome outcome = run_sweep_relayed(spec, out_dir, Shard{}, threads, resume, max_runs,
                                                 reference_only, std::move(progress));
  return sweep_result(outcome, out_dir);
}

// ---------------------------------------------------------------------------
// A sweep in shards run elsewhere (rendezvous.sweep(..., executor=client)): the
// layout and the two steps of sweep-submit (include/rendezvous/sweep/slurm.hpp).
// Shard K runs `rendezvous sweep --shard K/N --out DIR/shards/K --resume`'s
// run_sweep; the merge is sweep-merge's merge_sweeps of DIR/shards/1..N into DIR.
// ---------------------------------------------------------------------------

/// The parsed sweep as a worker needs it: the scenario text (sweep block
/// included), its run count and fingerprint.
py::dict sweep_spec(const std::string& path, const std::string& text,
                    const std::vector<std::string>& overrides) {
  const SweepSpec spec = sweep_spec_of(path, text, overrides);
  py::dict out;
  out["base_text"] = spec.base_text;
  out["runs"] = spec.num_runs();
  out["fingerprint"] = spec.fingerprint_hex();
  return out;
}

/// One shard into shard_dir(dir, index), continuing its journal (as an array task
/// of sweep-submit does).
py::dict sweep_shard(const std::string& origin, const std::string& text,
                     const std::vector<std::string>& overrides, const std::string& dir, int index,
                     int count, int threads, bool reference_only) {
  const SweepSpec spec = parse_sweep_text(text, overrides, origin);
  const Shard shard = parse_shard(std::to_string(index) + "/" + std::to_string(count));
  const std::string out_dir = shard_dir(dir, index);
  const SweepOutcome o =
      run_sweep_relayed(spec, out_dir, shard, threads, true, -1, reference_only, py::none());
  py::dict out = outcome_counts(o);
  out["dir"] = out_dir;
  return out;
}

/// (index, runs, done) of every shard of dir from its journal (read_shard_states:
/// a journal of another sweep or shard count is a SweepError).
std::vector<std::tuple<int, long, long>> sweep_shard_states(const std::string& dir,
                                                            const std::string& fingerprint, int shards,
                                                            long runs) {
  SubmissionRecord record;
  record.fingerprint = fingerprint;
  record.shards = shards;
  record.runs = runs;
  std::vector<std::tuple<int, long, long>> out;
  for (const ShardState& s : read_shard_states(dir, record)) out.emplace_back(s.index, s.runs, s.done);
  return out;
}

/// merge_sweeps(shard_dirs(dir, shards), dir), then the rows as sweep() returns them.
py::dict sweep_merge(const std::string& dir, int shards) {
  SweepOutcome outcome;
  {
    py::gil_scoped_release nogil;
    outcome = merge_sweeps(shard_dirs(dir, shards), dir);
  }
  return sweep_result(outcome, dir);
}

}  // namespace
}  // namespace rendezvous::python

PYBIND11_MODULE(_rendezvous, m) {
  using namespace rendezvous;
  namespace rp = rendezvous::python;
  m.doc() = "Compiled core of the rendezvous package (import rendezvous instead).";

  // Caller mistakes are ValueErrors whose message is the CLI's error line. pybind11
  // tries the most recently registered translator first: the subclasses come last.
  auto& invalid = py::register_exception<InvalidArgument>(m, "InvalidArgument", PyExc_ValueError);
  py::register_exception<ScenarioError>(m, "ScenarioError", invalid.ptr());
  py::register_exception<SweepError>(m, "SweepError", invalid.ptr());
  py::register_exception<OutputError>(m, "OutputError", PyExc_OSError);

  py::class_<Scenario, std::shared_ptr<Scenario>>(m, "Scenario")
      .def_static("load", &load_scenario, py::arg("path"), py::arg("overrides"),
                  "load_scenario(path, overrides): read, override, validate")
      .def_static("parse", &parse_scenario_text, py::arg("text"), py::arg("overrides"),
                  py::arg("origin"), "parse_scenario_text(text, overrides, origin)")
      .def("to_yaml", [](const Scenario& s) { return emit_resolved(s); })
      .def("describe", [](const Scenario& s) { return summarize_scenario(s); })
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("seed", &Scenario::seed)
      .def_property_readonly("robot_names",
                             [](const Scenario& s) {
                               std::vector<std::string> v;
                               for (const RobotSetup& r : s.setup.robots) v.push_back(r.name);
                               return v;
                             })
      .def_property_readonly("model_names",
                             [](const Scenario& s) {
                               std::vector<std::string> v;
                               for (const RobotSetup& r : s.setup.robots) v.push_back(r.model->name());
                               return v;
                             })
      .def_property_readonly("num_dofs",
                             [](const Scenario& s) { return s.setup.robots.front().model->num_dofs(); })
      .def_property_readonly("duration", [](const Scenario& s) { return s.setup.stop.duration; })
      .def_property_readonly("delta", [](const Scenario& s) { return s.setup.sensing.delta; });

  py::class_<rp::RunHandle, std::shared_ptr<rp::RunHandle>>(m, "RunHandle")
      .def("arrays", [](const rp::RunHandle& h) { return rp::pack_samples(*h.scenario, h.result); })
      .def(
          "summary_json",
          [](const rp::RunHandle& h, bool timing) {
            return summary_to_json(*h.scenario, h.result.summary, timing).dump();
          },
          py::arg("timing"))
      .def(
          "save",
          [](const rp::RunHandle& h, const std::string& dir, bool timing) {
            WriteOptions w;
            w.timing = timing;
            py::gil_scoped_release nogil;
            write_run_output(dir, *h.scenario, h.result, w);
          },
          py::arg("dir"), py::arg("timing"))
      .def_property_readonly("engine", [](const rp::RunHandle& h) { return h.result.engine; })
      .def_readonly("laws", &rp::RunHandle::laws)
      .def_property_readonly("engine_note", [](const rp::RunHandle& h) { return h.result.engine_note; })
      .def_property_readonly("status",
                             [](const rp::RunHandle& h) { return to_string(h.result.summary.status); })
      .def_property_readonly("scenario", [](const rp::RunHandle& h) {
        return std::const_pointer_cast<Scenario>(h.scenario);
      });

  m.def("run", &rp::run, py::arg("scenario"), py::arg("engine"), py::arg("threads"), py::arg("record"),
        py::arg("progress"), py::arg("laws"));
  m.def("law_names", &law_names,
        "The built-in control laws, the values of the scenario key controller.law.");

  py::class_<rp::Observation, std::shared_ptr<rp::Observation>>(
      m, "Observation",
      "What a Python control law sees at one evaluation for robot `robot`: Problem 1's "
      "information only (its own state and theta_hat, per neighbour (a_ij, g_ij, gd_ij)) and "
      "the references (5) derived from it. Each read of an array attribute returns a new copy.")
      .def_readonly("robot", &rp::Observation::robot, "this robot's index")
      .def_property_readonly(
          "x", [](const rp::Observation& o) { return rp::to_numpy(o.x); }, "own physical state x_i")
      .def_property_readonly(
          "q", [](const rp::Observation& o) { return rp::to_numpy(o.structure->q(o.x)); },
          "own generalized position q_i")
      .def_property_readonly(
          "qd", [](const rp::Observation& o) { return rp::to_numpy(o.structure->qd(o.x)); },
          "own generalized velocity qd_i")
      .def_property_readonly(
          "theta_hat", [](const rp::Observation& o) { return rp::to_numpy(o.theta_hat); },
          "own parameter estimate")
      .def_property_readonly(
          "neighbours",
          [](const rp::Observation& o) {
            py::list out;
            for (const NeighbourMeasurement& n : o.neighbours)
              out.append(py::make_tuple(n.a_ij, rp::to_numpy(n.g_ij), rp::to_numpy(n.gd_ij)));
            return out;
          },
          "list of (a_ij, g_ij, gd_ij): weight, measured bearing, bearing rate")
      .def_property_readonly(
          "qd_r", [](const rp::Observation& o) { return rp::to_numpy(o.qd_r); }, "(5): sum_j a_ij g_ij")
      .def_property_readonly(
          "qdd_r", [](const rp::Observation& o) { return rp::to_numpy(o.qdd_r); },
          "sum_j a_ij gd_ij (NOTES item 3)")
      .def_property_readonly(
          "s", [](const rp::Observation& o) { return rp::to_numpy(o.s); }, "(5): qd - qd_r")
      .def_readonly("active_bearings", &rp::Observation::active_bearings, "number of non-zero bearings")
      .def_property_readonly("num_dofs",
                             [](const rp::Observation& o) { return o.structure->num_dofs(); })
      .def_property_readonly("num_params",
                             [](const rp::Observation& o) { return o.structure->num_params(); })
      .def_property_readonly("param_names",
                             [](const rp::Observation& o) { return o.structure->param_names(); })
      .def(
          "regressor",
          [](const rp::Observation& o, const Eigen::VectorXd& acc, const Eigen::VectorXd& vel) {
            return Eigen::MatrixXd(o.structure->regressor(o.x, acc, vel));
          },
          py::arg("acc"), py::arg("vel"),
          "Y(x_i; acc, vel) of Property 3 for this robot's own state: M acc + C vel + G = Y theta");
  m.def("run_batch", &rp::run_batch, py::arg("scenarios"), py::arg("engine"), py::arg("threads"),
        py::arg("chunk"), py::arg("progress"));
  m.def("sweep", &rp::sweep, py::arg("path"), py::arg("text"), py::arg("overrides"), py::arg("out_dir"),
        py::arg("threads"), py::arg("resume"), py::arg("max_runs"), py::arg("reference_only"),
        py::arg("progress"));
  m.def("sweep_spec", &rp::sweep_spec, py::arg("path"), py::arg("text"), py::arg("overrides"));
  m.def("sweep_shard", &rp::sweep_shard, py::arg("origin"), py::arg("text"), py::arg("overrides"),
        py::arg("dir"), py::arg("index"), py::arg("count"), py::arg("threads"),
        py::arg("reference_only"));
  m.def("sweep_shard_states", &rp::sweep_shard_states, py::arg("dir"), py::arg("fingerprint"),
        py::arg("shards"), py::arg("runs"));
  m.def("sweep_merge", &rp::sweep_merge, py::arg("dir"), py::arg("shards"));
}

#include "rendezvous/sim/simulation_setup.hpp"

#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

void SimulationSetup::validate() const {
  require(!robots.empty(), "simulation: the team has no robots");
  require(graph != nullptr, "simulation: no sensing graph");
  require(graph->num_nodes() == static_cast<int>(robots.size()), "simulation: the graph has ",
          graph->num_nodes(), " nodes but the team has ", robots.size(), " robots");
  int d = -1;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotSetup& r = robots[i];
    require(r.model != nullptr, "robots[", i, "]: no model");
    if (d < 0) d = r.model->num_dofs();
    require(r.model->num_dofs() == d, "robots[", i, "]: has ", r.model->num_dofs(),
            " generalized coordinates but robots[0] has ", d,
            "; bearings of one team live in one R^d");
    require(r.initial_state.size() == r.model->num_states(), "robots[", i,
            "].initial_state: expected ", r.model->num_states(), " entries, got ",
            r.initial_state.size());
    require(r.initial_state.allFinite(), "robots[", i, "].initial_state: must be finite");
    require(r.initial_theta_hat.size() == r.model->num_params(), "robots[", i,
            "].theta_hat: expected ", r.model->num_params(), " entries, got ",
            r.initial_theta_hat.size());
    require(r.initial_theta_hat.allFinite(), "robots[", i, "].theta_hat: must be finite");
    require(positive(r.gains.k_c), "robots[", i, "].gains.k_c: must be > 0, got ", r.gains.k_c);
    require(positive(r.gains.gamma), "robots[", i, "].gains.gamma: must be > 0, got ",
            r.gains.gamma);
  }
  require(std::isfinite(sensing.delta) && sensing.delta >= 0.0,
          "sensing.delta: must be >= 0, got ", sensing.delta);
  require(sensing.delta > 0.0 || sensing.coincidence != CoincidencePolicy::kRefuse,
          "sensing.delta: 0 selects the ideal bearing (2), which is singular where robots meet; "
          "set delta > 0 or choose sensing.coincidence: stop or merge");
  require(positive(sensing.coincidence_radius), "sensing.coincidence_radius: must be > 0, got ",
          sensing.coincidence_radius);
  require(positive(integrator.step), "integrator.step: must be > 0, got ", integrator.step);
  if (integrator.kind == IntegratorKind::kDormandPrince54) {
    require(positive(integrator.rtol), "integrator.rtol: must be > 0, got ", integrator.rtol);
    require(positive(integrator.atol), "integrator.atol: must be > 0, got ", integrator.atol);
    require(positive(integrator.min_step), "integrator.min_step: must be > 0, got ",
            integrator.min_step);
    require(positive(integrator.max_step) && integrator.max_step >= integrator.min_step,
            "integrator.max_step: must be >= min_step, got ", integrator.max_step);
  }
  if (controller.mode == ControllerTiming::kSampled) {
    require(positive(controller.rate_hz), "controller.rate_hz: must be > 0, got ",
            controller.rate_hz);
  }
  require(positive(stop.duration), "simulation.duration: must be > 0, got ", stop.duration);
  require(!stop.rendezvous_hold_s || (std::isfinite(*stop.rendezvous_hold_s) &&
                                      *stop.rendezvous_hold_s >= 0.0),
          "simulation.stop_after_rendezvous_s: must be >= 0");
  require(positive(stop.divergence_bound), "simulation.divergence_bound: must be > 0, got ",
          stop.divergence_bound);
  require(positive(output.rate_hz), "simulation.output_rate_hz: must be > 0, got ",
          output.rate_hz);
  double last = 0.0;
  for (std::size_t k = 0; k < events.size(); ++k) {
    const RelocateEvent& e = events[k];
    require(std::isfinite(e.time) && e.time >= 0.0 && e.time <= stop.duration, "events[", k,
            "].time: must be in [0, duration], got ", e.time);
    require(e.time >= last, "events[", k, "].time: events must be sorted by time, got ", e.time,
            " after ", last);
    last = e.time;
    require(e.robot >= 0 && e.robot < static_cast<int>(robots.size()), "events[", k,
            "].robot: out of range [0, ", robots.size(), "), got ", e.robot);
    const RobotModel& m = *robots[e.robot].model;
    require(e.pose.size() == m.num_pose(), "events[", k, "].pose: expected ", m.num_pose(),
            " entries, got ", e.pose.size());
    require(e.pose.allFinite(), "events[", k, "].pose: must be finite");
  }
}

}  // namespace rendezvous

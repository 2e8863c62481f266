// The optimised engine chooses its kernel from what each model declares
// (RobotModel::kernel_spec, model/kernel_spec.hpp) and from nothing else: a model of
// another class that declares a point mass's kernel runs on it with the same bits, and
// one that declares none is refused by name and runs on the reference.

#include <memory>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/two_link_arm.hpp"
#include "rendezvous/model/underwater_vehicle.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sim/engine.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous::fast {
namespace {

/// A user's model (not one of the library's classes) with a point mass's dynamics,
/// forwarded to one, that declares `spec` as its kernel (or none).
class ForwardingModel final : public RobotModel {
 public:
  ForwardingModel(std::shared_ptr<const RobotModel> inner, std::optional<KernelSpec> spec)
      : inner_(std::move(inner)), spec_(spec) {}

 private:
  using X = Eigen::Ref<const Eigen::VectorXd>;
  int do_num_dofs() const override { return inner_->num_dofs(); }
  int do_num_params() const override { return inner_->num_params(); }
  int do_num_states() const override { return inner_->num_states(); }
  int do_num_inputs() const override { return inner_->num_inputs(); }
  int do_num_pose() const override { return inner_->num_pose(); }
  std::string do_name() const override { return "forwarding_point_mass"; }
  std::vector<std::string> do_param_names() const override { return inner_->param_names(); }
  std::vector<std::string> do_state_names() const override { return inner_->state_names(); }
  Eigen::VectorXd do_q(const X& x) const override { return inner_->q(x); }
  Eigen::VectorXd do_qd(const X& x) const override { return inner_->qd(x); }
  Eigen::MatrixXd do_regressor(const X& x, const X& a, const X& b) const override {
    return inner_->regressor(x, a, b);
  }
  Eigen::VectorXd do_input_from_force(const X& x, const X& tau) const override {
    return inner_->input_from_force(x, tau);
  }
  Eigen::VectorXd do_force_from_input(const X& x, const X& u) const override {
    return inner_->force_from_input(x, u);
  }
  Eigen::VectorXd do_rest_state(const X& pose) const override { return inner_->rest_state(pose); }
  Eigen::VectorXd do_pose(const X& x) const override { return inner_->pose(x); }
  const Eigen::VectorXd& do_theta() const override { return inner_->theta(); }
  Eigen::MatrixXd do_M(const X& x) const override { return inner_->M(x); }
  Eigen::MatrixXd do_C(const X& x) const override { return inner_->C(x); }
  Eigen::VectorXd do_G(const X& x) const override { return inner_->G(x); }
  Eigen::VectorXd do_state_derivative(const X& x, const X& u) const override {
    return inner_->state_derivative(x, u);
  }
  double do_default_footprint_radius() const override { return inner_->default_footprint_radius(); }
  std::unique_ptr<RobotModel> do_with_theta(const X& theta) const override {
    return std::make_unique<ForwardingModel>(std::shared_ptr<const RobotModel>(
                                                 inner_->with_theta(theta)),
                                             spec_);
  }
  std::optional<KernelSpec> do_kernel_spec() const override { return spec_; }

  std::shared_ptr<const RobotModel> inner_;
  std::optional<KernelSpec> spec_;
};

TEST(KernelSpec, EachModelDeclaresItsKernelAndParameters) {
  const UnicycleParameters burger = UnicycleParameters::turtlebot3_burger();
  const std::optional<KernelSpec> u = UnicycleModel(burger).kernel_spec();
  ASSERT_TRUE(u.has_value());
  EXPECT_EQ(u->kind, KernelKind::kUnicycle);
  EXPECT_EQ(u->mass, burger.mass);
  EXPECT_EQ(u->inertia, burger.inertia);
  EXPECT_EQ(u->head_offset, burger.head_offset);

  PointMassParameters pp;
  pp.dim = 3;
  pp.mass = 2.5;
  pp.gravity = 9.81;
  pp.drag = 0.3;
  const std::optional<KernelSpec> p = PointMassModel(pp).kernel_spec();
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->kind, KernelKind::kPointMass3);
  EXPECT_EQ(p->mass, 2.5);
  EXPECT_EQ(p->gravity, 9.81);
  EXPECT_EQ(p->drag, 0.3);
  pp.dim = 2;
  EXPECT_EQ(PointMassModel(pp).kernel_spec()->kind, KernelKind::kPointMass2);

  const std::optional<KernelSpec> a = TwoLinkArmModel(TwoLinkArmParameters{}).kernel_spec();
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->kind, KernelKind::kTwoLinkArm);
  EXPECT_EQ(a->gravity, TwoLinkArmParameters{}.gravity);
  const std::optional<KernelSpec> w =
      UnderwaterVehicleModel(UnderwaterVehicleParameters{}).kernel_spec();
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->kind, KernelKind::kUnderwater);
}

/// Four planar point masses of testing::point_masses, robot 2 replaced by a
/// ForwardingModel around its own model.
SimulationSetup with_forwarding_robot(std::optional<KernelSpec> spec) {
  SimulationSetup s = testing::point_masses(4, 2, 0.3, 3.0);
  s.robots[2].model = std::make_shared<ForwardingModel>(s.robots[2].model, spec);
  return s;
}

TEST(KernelSpec, AModelOfAnotherClassRunsOnTheKernelItDeclares) {
  const SimulationSetup plain = testing::point_masses(4, 2, 0.3, 3.0);
  const SimulationSetup forwarded = with_forwarding_robot(plain.robots[2].model->kernel_spec());
  ASSERT_TRUE(FastSimulator::supports(forwarded).supported) << FastSimulator::supports(forwarded).reason;
  EngineOptions o;
  o.kind = EngineKind::kOptimised;
  const RunResult a = run_simulation(plain, o);
  const RunResult b = run_simulation(forwarded, o);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k)
    for (std::size_t i = 0; i < a.samples[k].robots.size(); ++i)
      ASSERT_EQ(a.samples[k].robots[i].x, b.samples[k].robots[i].x) << "sample " << k << " robot " << i;
  EXPECT_EQ(a.summary.final_spread, b.summary.final_spread);

  // What it declares is what the kernel reads: another mass changes the run.
  KernelSpec heavier = *plain.robots[2].model->kernel_spec();
  heavier.mass *= 2.0;
  const RunResult c = run_simulation(with_forwarding_robot(heavier), o);
  EXPECT_NE(a.samples.back().robots[2].x, c.samples.back().robots[2].x);
}

TEST(KernelSpec, AModelWithoutAKernelIsRefusedByNameAndRunsOnTheReference) {
  const SimulationSetup s = with_forwarding_robot(std::nullopt);
  const Support sup = FastSimulator::supports(s);
  EXPECT_FALSE(sup.supported);
  EXPECT_EQ(sup.reason, "model 'forwarding_point_mass' has no fast kernel");
  const RunResult r = run_simulation(s, EngineOptions{});  // auto
  EXPECT_EQ(r.engine, "reference");
  EXPECT_EQ(r.engine_note, "reference engine: model 'forwarding_point_mass' has no fast kernel");
  EngineOptions o;
  o.kind = EngineKind::kOptimised;
  EXPECT_THROW(run_simulation(s, o), InvalidArgument);
}

}  // namespace
}  // namespace rendezvous::fast

#pragma once

// The per-robot arithmetic of the optimised velocity path (private header): Section V's
// virtual controller, law (21) integrated on a virtual unicycle (10) and the robot that
// tracks its (v, omega), over structure-of-arrays data. Built for baseline x86-64, for
// x86-64-v3 and for AVX-512F (velocity_path_kernel_base.cpp, _v3.cpp, _avx512.cpp) and
// picked at run time by VelocityArrays::isa, as the lane kernel (lane_isa_resolve);
// every build gives the same bits (every FMA is an explicit mul_add, src/fast is
// compiled with -ffp-contract=off).

namespace rendezvous::fast {

/// Pointers into the velocity path's arrays, robot r at index r; ranges [b, e) with
/// e - b a multiple of 4 (the arrays are padded with robots at rest).
struct VelocityArrays {
  double* x[5];       ///< x_o, y_o, phi, v, omega: the robot's state (9)
  double* th[2];      ///< theta_hat = [m, I / l^2] estimates (21)
  double* eta[2];     ///< the virtual unicycle's (v, omega) of (10): the command
  double* u[2];       ///< the virtual unicycle's input u = J^{-T} tau of the last update
  double* thd[2];     ///< theta_hat' of the last update, held over the interval
  const double* l;    ///< head offset (11)
  const double* kc;   ///< k_c of (21)
  const double* gam;  ///< gamma of (21)
  const double* mv;   ///< virtual mass m_v
  const double* Iv;   ///< virtual inertia I_v
  double* sn;         ///< sin, cos of phi at the current state (kinematics())
  double* cs;
  double* q[2];                                 ///< head point (11)
  double* qd[2];                                ///< its velocity (12)
  const double* r[2];                           ///< (5): qd_r = sum_j a_ij g_ij, per robot
  const double* a[2];                           ///< qdd_r = sum_j a_ij gd_ij (NOTES item 3)
  const double* keep;                           ///< 0: IsolatedPolicy::kZeroForce and no bearing; else 1
  double max_speed = 0.0, max_turn_rate = 0.0;  ///< the hardware limits
  double time_constant = 0.0;                   ///< the robot's lag; 0 = exact
  int isa = 0;  ///< the build to run: 0 baseline, 1 x86-64-v3, 2 AVX-512F (lane_isa_resolve)
};

/// sin, cos of phi and the kinematics (11)-(12) of robots [b, e).
void velocity_kinematics(const VelocityArrays& s, int b, int e);
/// One command update of robots [b, e) over an interval dt (ClosedLoop::velocity_update):
/// law (21) on the robot's pose and the virtual velocity eta with the sums r, a, then
/// one explicit-Euler step of (10), eta <- clamp(eta + dt Mbar_v^{-1} u); u and
/// theta_hat' are held. Needs sn, cs of the current state.
void velocity_command(const VelocityArrays& s, int b, int e, double dt);
/// time_constant = 0: v, omega <- clamp(eta) (the robot moves with the command).
void velocity_apply_exact(const VelocityArrays& s, int b, int e);
/// One classical RK4 step of length h of robots [b, e): kinematics (9) with the
/// first-order lag towards clamp(eta) (VelocityTrackingUnicycle) and theta_hat' held.
/// Needs sn, cs of the current state; leaves sn, cs, q and qd those of the new state
/// (velocity_kinematics()).
void velocity_plant_step(const VelocityArrays& s, int b, int e, double h);

}  // namespace rendezvous::fast

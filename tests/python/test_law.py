"""Your own law from Python: a callable through the one ControlLaw interface,
with Problem 1's information and nothing more."""
import numpy as np
import pytest

import rendezvous
from conftest import SMALL

K_C, GAMMA = 5.0, 0.5


def adaptive_py(obs):
    """Law (4) written with the observation alone."""
    Y = obs.regressor(obs.qdd_r, obs.qd_r)
    tau = -K_C * obs.s + obs.qd_r + Y @ obs.theta_hat
    return tau, -GAMMA * Y.T @ obs.s


def team(mass, scale):
    """Three planar point masses at rest, robot 0 at the origin; positions x scale."""
    return {
        "name": "law_team", "seed": 1,
        "team": {"count": 3, "model": {"type": "point_mass", "dim": 2, "mass": mass},
                 "initial": {"poses": [[0.0, 0.0], [2.0 * scale, 0.5 * scale],
                                       [-1.0 * scale, 1.5 * scale]]},
                 "theta_hat": "zeros"},
        "graph": {"type": "complete"},
        "controller": {"k_c": K_C, "gamma": GAMMA},
        "sensing": {"delta": 0.3},
        "integrator": {"type": "rk4", "step": 0.002},
        "simulation": {"duration": 1.0, "output_rate_hz": 10},
    }


def test_the_adaptive_law_in_python_matches_the_built_in_law():
    sc = rendezvous.Scenario.from_dict(SMALL)
    ref = rendezvous.run(sc, engine="reference")
    mine = rendezvous.run(sc, law=adaptive_py)
    assert mine.engine == "reference"
    summary_only = rendezvous.run(sc, law=adaptive_py, record=False)
    assert summary_only.engine == "reference" and "own control law" in summary_only.engine_note
    assert mine.laws == ["python:adaptive_py"] * 3 and ref.laws == ["adaptive"] * 3
    for name in ("q", "qd", "tau", "theta_hat", "V", "V_dot", "total_distance"):
        np.testing.assert_allclose(getattr(mine, name), getattr(ref, name), rtol=1e-9,
                                   atol=1e-12, err_msg=name)


def test_a_law_per_robot_by_list_and_by_name():
    def still(obs):
        return np.zeros(obs.num_dofs), np.zeros(obs.num_params)
    sc = rendezvous.Scenario.from_dict(SMALL)
    r = rendezvous.run(sc, law={"pm_1": still})
    assert r.laws == ["adaptive", "python:still", "adaptive"]
    np.testing.assert_array_equal(r.q[:, 1], np.broadcast_to(r.q[0, 1], r.q[:, 1].shape))
    assert np.ptp(r.q[:, 0, 0]) > 0.01
    r2 = rendezvous.run(sc, law=[None, still, None])
    np.testing.assert_array_equal(r2.q, r.q)
    with pytest.raises(rendezvous.InvalidArgument, match="law: no robot named pm_9"):
        rendezvous.run(sc, law={"pm_9": still})
    with pytest.raises(rendezvous.InvalidArgument, match="one entry per robot"):
        rendezvous.run(sc, law=[still])


def first_observations(scenario):
    seen = {}

    def spy(obs):
        seen.setdefault(obs.robot, obs)
        return adaptive_py(obs)
    rendezvous.run(scenario, law=spy, record=False)
    return seen


PUBLIC = {"robot", "x", "q", "qd", "theta_hat", "neighbours", "qd_r", "qdd_r", "s",
          "active_bearings", "num_dofs", "num_params", "param_names", "regressor"}


def test_an_observation_holds_only_problem_1_information():
    obs = first_observations(team(1.5, 1.0))[0]
    assert {n for n in dir(obs) if not n.startswith("_")} == PUBLIC
    for name in ("theta", "mass", "model", "structure", "positions", "states", "setup"):
        with pytest.raises(AttributeError):
            getattr(obs, name)
    with pytest.raises(AttributeError):
        obs.theta = 1.0  # no place to smuggle anything in either
    a, g, gd = obs.neighbours[0]
    assert a == 1.0 and np.linalg.norm(g) == pytest.approx(1.0)


def test_a_law_cannot_tell_the_true_mass_or_the_neighbours_distances():
    # The same law on two teams that differ in every true mass (1.5 vs 4.0 kg) and
    # in every distance (x2): robot 0's first observation is identical, so nothing
    # the law receives depends on them (bearings are scale-free; all start at rest).
    a = first_observations(team(1.5, 1.0))[0]
    b = first_observations(team(4.0, 2.0))[0]
    for name in ("x", "q", "qd", "theta_hat", "qd_r", "qdd_r", "s"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert len(a.neighbours) == len(b.neighbours) == 2
    for (wa, ga, gda), (wb, gb, gdb) in zip(a.neighbours, b.neighbours):
        assert wa == wb
        np.testing.assert_allclose(ga, gb, rtol=0, atol=1e-15)
        np.testing.assert_array_equal(gda, gdb)
    acc, vel = np.array([0.3, -0.2]), np.array([1.0, 2.0])
    np.testing.assert_array_equal(a.regressor(acc, vel), b.regressor(acc, vel))
    # ... while the plants do differ: the same inputs move the heavier team less.
    ra = rendezvous.run(team(1.5, 1.0), law=adaptive_py)
    rb = rendezvous.run(team(4.0, 1.0), law=adaptive_py)
    assert not np.array_equal(ra.q, rb.q)


def test_law_errors_name_the_law():
    sc = rendezvous.Scenario.from_dict(SMALL)

    def wrong_size(obs):
        return np.zeros(3), np.zeros(1)

    def not_a_pair(obs):
        return np.zeros(2)

    def raises(obs):
        raise ZeroDivisionError("inside the law")
    with pytest.raises(rendezvous.InvalidArgument,
                       match="control law 'python:wrong_size': returned tau with 3 entries, "
                             "expected 2"):
        rendezvous.run(sc, law=wrong_size)
    with pytest.raises(rendezvous.InvalidArgument,
                       match=r"control law 'python:not_a_pair': must return \(tau, theta_hat_dot\)"):
        rendezvous.run(sc, law=not_a_pair)
    with pytest.raises(ZeroDivisionError, match="inside the law"):
        rendezvous.run(sc, law=raises)
    with pytest.raises(rendezvous.InvalidArgument, match="engine optimised: robots\\[0\\] has its "
                                                         "own control law"):
        rendezvous.run(sc, law=adaptive_py, engine="optimised", record=False)

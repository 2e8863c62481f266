"""The built-in baseline laws from Python (docs/baselines.md): law="frozen" and the
scenario key controller.law select the same C++ law, the result says which ran."""
import numpy as np
import pytest

import rendezvous
from conftest import SMALL


def test_laws_lists_the_registered_laws():
    assert rendezvous.LAWS == ("adaptive", "frozen", "known", "kinematic")


def test_a_law_name_and_the_scenario_key_run_the_same_law():
    sc = rendezvous.Scenario.from_dict(SMALL)
    by_name = rendezvous.run(sc, law="frozen")
    by_key = rendezvous.run(sc.with_overrides("controller.law=frozen"))
    assert by_name.laws == ["frozen"] * 3 == by_key.laws
    assert by_name.summary["laws"] == ["frozen"] * 3
    assert by_name.engine == "reference"  # only the reference runs a law of its own
    np.testing.assert_array_equal(by_name.q, by_key.q)
    # Frozen: theta_hat stays at theta_hat(0) = 0 bit for bit; the adaptive law moves it.
    assert np.all(by_name.theta_hat == 0.0)
    adaptive = rendezvous.run(sc)
    assert adaptive.laws == ["adaptive"] * 3
    assert np.any(adaptive.theta_hat[-1] != 0.0)
    assert by_name.summary["control_effort_N2s"] > 0.0


def test_known_starts_and_stays_at_the_models_theta():
    r = rendezvous.run(SMALL, law="known")
    theta = np.array([rb["theta"] for rb in r.summary["robots"]])
    for k in (0, -1):
        np.testing.assert_array_equal(r.theta_hat[k], theta)


def test_a_bad_law_name_names_the_key():
    with pytest.raises(rendezvous.ScenarioError) as e:
        rendezvous.run(SMALL, law="pid")
    assert str(e.value) == ("controller.law: unknown control law 'pid' (expected one of: "
                            "adaptive, frozen, known, kinematic)")
    with pytest.raises(rendezvous.ScenarioError, match="realism.actuation.command: velocity"):
        rendezvous.run(SMALL, law="kinematic")


def test_control_effort_is_the_integral_of_tau_squared():
    # Recorded at every step (500 Hz = 1 / step), the right-endpoint sum of
    # sum_i |tau_i|^2 over the samples is the summary's control effort.
    sc = rendezvous.Scenario.from_dict(SMALL, ["simulation.output_rate_hz=500"])
    r = rendezvous.run(sc, law="frozen")
    t = r.t
    tau2 = (r.tau ** 2).sum(axis=(1, 2))
    expected = float(np.sum(np.diff(t) * tau2[1:]))
    assert expected > 0.0
    assert r.summary["control_effort_N2s"] == pytest.approx(expected, rel=1e-12)
    # The batch table carries it, the optimised engine's (the adaptive law's force path)
    # within 1e-9 of the reference's (docs/simulator.md, "Agreement").
    tab = rendezvous.run_batch([sc.with_overrides("controller.law=frozen"), sc], progress=None)
    assert tab["control_effort"][0] == r.summary["control_effort_N2s"]
    reference = rendezvous.run(sc, engine="reference").summary["control_effort_N2s"]
    assert reference > 0.0
    assert tab["control_effort"][1] == pytest.approx(reference, rel=1e-9)

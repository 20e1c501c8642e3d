"""The bindings against the Rust library: values equal to the CLI's (1e-12),
independent checks (finite differences, energy), located exceptions, the GIL."""

import json
import os
import threading
import time

import numpy as np
import pytest

import compound
from conftest import path

MODEL = path("models", "material_loader.yaml")
TRACK = path("scenarios", "loader_tracking_eos.yaml")
SHIPPED = ["material_loader.yaml", "four_bar.yaml", "slider_crank.yaml", "planar_3r.yaml",
           "spatial_loop.yaml", "material_loader.urdf"]


def close(a, b, tol=1e-12):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    assert np.all(np.abs(a - b) <= tol * np.maximum(1.0, np.abs(b))), (a, b)


def numbers_equal(a, b, tol=1e-12):
    """Recursive equality of JSON values, numbers to tol."""
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            numbers_equal(a[k], b[k], tol)
    elif isinstance(a, list):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            numbers_equal(x, y, tol)
    elif isinstance(a, float) or isinstance(b, float):
        assert abs(a - b) <= tol * max(1.0, abs(b)), (a, b)
    else:
        assert a == b


@pytest.mark.parametrize("name", SHIPPED)
def test_check_equals_cli(cli, name):
    m = compound.load_model(path("models", name))
    numbers_equal(m.check(), json.loads(cli("check", path("models", name), "--json")))
    assert len(m.coordinates) == m.nq and len(m.q0) == m.nq
    close(m.constraints(m.q0), np.zeros(m.nc), 1e-9)


def test_parameters_equal_cli_set(cli):
    m = compound.load_model(MODEL, parameters={"L3": 2.25})
    numbers_equal(m.check(), json.loads(cli("check", MODEL, "--json", "--set", "L3=2.25")))
    assert m.check() != compound.load_model(MODEL).check()


def test_fk_ik_equal_cli(cli):
    m = compound.load_model(MODEL)
    y = m.q0[[m.coordinates.index(n) for n in m.inputs]] + 0.05
    q = m.forward_kinematics(y)
    ref = json.loads(cli("fk", MODEL, "--y", ",".join(repr(float(x)) for x in y), "--json"))
    close(q, [ref["q"][n] for n in m.coordinates])
    z = m.jacobians(q)["s"]
    q2 = m.inverse_kinematics(z)
    ref = json.loads(cli("ik", MODEL, "--z", ",".join(repr(float(x)) for x in z), "--json"))
    close(q2, [ref["q"][n] for n in m.coordinates])


def test_jacobians_match_finite_differences():
    m = compound.load_model(MODEL)
    q = m.q0 + 0.01
    j = m.jacobians(q)
    close(j["phi"], m.constraints(q), 1e-15)
    h = 1e-6
    for i in range(m.nq):
        e = np.zeros(m.nq)
        e[i] = h
        jp, jm = m.jacobians(q + e), m.jacobians(q - e)
        for f, df in (("phi", "phi_q"), ("r", "r_q"), ("s", "s_q")):
            fd = (jp[f] - jm[f]) / (2 * h)
            assert np.max(np.abs(fd - j[df][:, i])) < 1e-7, (f, i)


def test_dynamics_mass_matrix_gives_the_simulated_kinetic_energy():
    run = compound.simulate(path("scenarios", "loader_conservative.yaml"), overrides={"duration": 0.01},
                            convergence_check=False)
    m = compound.load_model(MODEL)
    M, S, QA = m.dynamics(run.q[0], run.qdot[0])
    close(M, M.T, 1e-14)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    t0 = 0.5 * run.qdot[0] @ M @ run.qdot[0]
    close(t0, run["kinetic_energy"][0], 1e-12)
    # At rest S = 0 (velocity products), gravity unchanged.
    M0, S0, QA0 = m.dynamics(run.q[0], np.zeros(m.nq))
    close(S0, np.zeros(m.nq), 1e-15)
    close(QA0, QA, 1e-15)


def test_chart_h_spans_the_constraint_tangent_and_is_a_right_inverse():
    m = compound.load_model(MODEL)
    c = m.chart(m.q0)
    j = m.jacobians(m.q0)
    # Phi_q H = 0 and [s_q; V^T] H = I (Eq. 4.28: q' = H w').
    close(j["phi_q"] @ c["H"], np.zeros((m.nc, m.ny)), 1e-10)
    close(np.vstack([j["s_q"], c["V"].T]) @ c["H"], np.eye(m.ny), 1e-10)
    close(c["E"], np.zeros(m.nq), 1e-15)


def test_simulate_equals_cli_run(cli, tmp_path):
    ov = {"duration": 0.2, "controller.kp": 150.0}
    run = compound.simulate(TRACK, overrides=ov, out=tmp_path / "py", convergence_check=False)
    cli("simulate", TRACK, "--set", "duration=0.2", "--set", "controller.kp=150", "--no-convergence-check",
        "--quiet", "--out", str(tmp_path / "cli"))
    header = open(tmp_path / "cli" / "trajectory.csv").readline().strip().split(",")
    data = np.loadtxt(tmp_path / "cli" / "trajectory.csv", delimiter=",", skiprows=1)
    close(run.t, data[:, 0])
    for i, n in enumerate(run.coordinates):
        close(run.q[:, i], data[:, header.index(n)])
        close(run.qdot[:, i], data[:, header.index(n + "_dot")])
    assert set(run.columns) == set(header)
    cli_summary = json.load(open(tmp_path / "cli" / "summary.json"))
    assert run.summary["overrides"] == cli_summary["overrides"] == {"duration": 0.2, "controller.kp": 150.0}
    numbers_equal(run.metrics, json.load(open(tmp_path / "cli" / "metrics.json")))


def test_errors_are_exceptions_with_located_messages(tmp_path):
    with pytest.raises(compound.CompoundError, match="did you mean 'L3'"):
        compound.load_model(MODEL, parameters={"L33": 1.0})
    bad = tmp_path / "bad.yaml"
    bad.write_text("bodies:\n  - name: b\n    mass: [1\n")
    with pytest.raises(compound.CompoundError) as e:
        compound.load_model(bad)
    assert f"{bad}:" in str(e.value)
    with pytest.raises(compound.CompoundError, match="did you mean 'controller.kp'"):
        compound.simulate(TRACK, overrides={"controller.kpp": 1})
    with pytest.raises(compound.CompoundError, match="needs 7"):
        compound.load_model(MODEL).constraints([0.0, 1.0])
    with pytest.raises(compound.CompoundError, match="not finite"):
        compound.load_model(MODEL).constraints([np.nan] * 7)


def test_two_threads_versus_sequential_wall_time(record_property):
    """Reported, not asserted: the GIL is released, so two threads overlap."""
    ov = {"duration": 0.5}

    def one():
        compound.simulate(TRACK, overrides=ov, convergence_check=False)

    t = time.perf_counter()
    one()
    one()
    seq = time.perf_counter() - t
    t = time.perf_counter()
    th = [threading.Thread(target=one) for _ in range(2)]
    for x in th:
        x.start()
    for x in th:
        x.join()
    par = time.perf_counter() - t
    record_property("sequential_s", seq)
    record_property("two_threads_s", par)
    print(f"\nGIL: two simulations sequential {seq:.3f} s, two threads {par:.3f} s "
          f"(ratio {par / seq:.2f}, load {os.getloadavg()[0]:.1f})")

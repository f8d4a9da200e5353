"""Systems against independent numpy/scipy computations: eigh of (K, M),
the eigenvalues of the state matrix built here, a batched dense solve of
the frequency response, and python-control on the state space."""

import numpy as np
import pytest
import scipy.linalg

import bodyvib


def test_matrices_are_symmetric_and_mass_is_definite(system):
    for name in ("M", "C", "K"):
        a = getattr(system, name)
        np.testing.assert_allclose(a, a.T, rtol=0, atol=1e-9 * np.abs(a).max())
    assert np.linalg.eigvalsh(system.M).min() > 0
    assert system.coordinates == ["x1", "z1", "th1", "th2", "th3", "th4", "th5"]
    assert system.inputs == ["seat"]


def test_modes_equal_scipy_eigh(system):
    modes = system.modes()
    w2, phi = scipy.linalg.eigh(system.K, system.M)
    np.testing.assert_allclose(modes.omega_rad_s, np.sqrt(w2), rtol=1e-9)
    np.testing.assert_allclose(modes.frequency_hz, np.sqrt(w2) / (2 * np.pi), rtol=1e-9)
    # Mass-normalised shapes, equal to scipy's up to sign.
    shapes = modes.shapes
    np.testing.assert_allclose(shapes.T @ system.M @ shapes, np.eye(system.n), atol=1e-9)
    for k in range(system.n):
        s = np.sign(shapes[:, k] @ system.M @ phi[:, k])
        np.testing.assert_allclose(shapes[:, k], s * phi[:, k], atol=1e-7)
    assert modes.elastic.all() and len(modes) == 7
    # The seed paper's Table 6: the first natural frequency is 2.724 rad/s.
    assert abs(modes.omega_rad_s[0] - 2.724) < 1e-3


def test_lowest_modes_found_sparse_equal_scipy_eigh(system):
    model = bodyvib.Model.load("seated7")
    low = model.lowest_modes(4)
    w2, phi = scipy.linalg.eigh(system.K, system.M)
    np.testing.assert_allclose(low.omega_rad_s, np.sqrt(w2[:4]), rtol=1e-9)
    assert isinstance(low, bodyvib.LowestModes) and len(low) == 4
    assert low.shapes.shape == (7, 4) and low.coordinates == system.coordinates
    np.testing.assert_allclose(low.shapes.T @ system.M @ low.shapes, np.eye(4), atol=1e-9)
    assert low.count_below >= 4 and low.checked_below_rad2_s2 > w2[3]
    # Effective masses against the dense modes' (a second method).
    np.testing.assert_allclose(low.effective_mass["seat"], system.modes().effective_mass["seat"][:4], rtol=1e-6, atol=1e-9)


def test_lowest_modes_refuse_bad_counts():
    model = bodyvib.Model.load("seated7")
    for count in (-1, 0):
        with pytest.raises(ValueError, match=f"count {count}: give 1 or more lowest modes"):
            model.lowest_modes(count)
    with pytest.raises(bodyvib.AnalysisError, match="asked for 8 of the lowest modes: give 1 to 7"):
        model.lowest_modes(8)


def test_damped_modes_equal_numpy_eig_of_the_state_matrix(system):
    n = system.n
    minv = np.linalg.inv(system.M)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ system.K, -minv @ system.C]])
    lam = np.linalg.eigvals(a)
    d = system.damped_modes()
    assert d.stable and d.residual < 1e-8
    ours = np.sort_complex(np.concatenate([d.poles[d.poles.imag > 0], d.poles[d.poles.imag > 0].conj(),
                                           d.poles[d.poles.imag == 0]]))
    np.testing.assert_allclose(ours, np.sort_complex(lam), rtol=1e-8, atol=1e-8)
    under = [k for k, kind in enumerate(d.kind) if kind == "underdamped"]
    p = d.poles[under]
    np.testing.assert_allclose(d.damping_ratio[under], -p.real / np.abs(p), rtol=1e-12)
    np.testing.assert_allclose(d.frequency_hz[under], np.abs(p) / (2 * np.pi), rtol=1e-12)


def dense_frf(system, f_hz):
    """Q = −Z⁻¹ Z_qu e with Z = K + jωC − ω²M, solved by numpy at every
    frequency; outputs' accelerations over the input's; the force
    F = eᵀ Z_uu e + eᵀ Z_quᵀ Q over the input's acceleration −ω²."""
    w = 2 * np.pi * np.asarray(f_hz)
    s = 1j * w[:, None, None]
    z = system.K + s * system.C + s * s * system.M
    zqu = system.K_qu + s * system.C_qu + s * s * system.M_qu
    zuu = system.K_uu + s * system.C_uu + s * s * system.M_uu
    e = np.ones((system.M_qu.shape[1], 1))
    q = -np.linalg.solve(z, zqu @ e)  # (points, n, 1)
    y = system.output_gains @ q + system.output_input_gains @ e
    force = (e.T @ zuu @ e + e.T @ np.swapaxes(zqu, 1, 2) @ q)[:, 0, 0]
    return y[:, :, 0], force / (-w * w)


def test_frf_equals_a_dense_numpy_solve(system):
    f = np.geomspace(0.3, 20.0, 400)
    r = system.frf(f)
    y, am = dense_frf(system, f)
    for i, name in enumerate(system.outputs):
        np.testing.assert_allclose(r.transmissibility(name), y[:, i], rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(r.apparent_mass, am, rtol=1e-8)
    np.testing.assert_allclose(r.impedance, am * 1j * 2 * np.pi * f, rtol=1e-8)
    assert r.input == "seat" and r.apparent_mass_unit == "kg"


def test_apparent_mass_tends_to_the_static_mass(system):
    # Far below the first mode the body moves with the seat: M(f) → Σm.
    r = system.frf([1e-3])
    total = system.modes().static_mass["seat"]
    assert abs(r.apparent_mass[0] - total) < 1e-4 * total


def test_frf_errors(system):
    with pytest.raises(ValueError, match="frequency"):
        system.frf([0.0])
    with pytest.raises(ValueError, match="no input `floor`"):
        system.frf([1.0], input="floor")
    with pytest.raises(ValueError, match="one-dimensional"):
        system.frf(np.ones((2, 2)))


def test_frf_at_an_undamped_resonance_is_an_analysis_error():
    from conftest import sdof_text

    model = bodyvib.Model.from_toml(sdof_text(zeta=0.0), "undamped.toml")
    with pytest.raises(bodyvib.AnalysisError, match="5 Hz"):
        model.assemble().frf([5.0])


def test_state_space_matches_the_frf(system):
    ss = system.state_space()
    assert ss.A.shape == (2 * system.n + 2, 2 * system.n + 2)
    f = np.array([0.5, 2.0, 5.0, 12.0])
    r = system.frf(f)
    row = ss.output("head_vertical_acc")
    force = ss.output("seat_force")
    for k, fk in enumerate(f):
        s = 2j * np.pi * fk
        h = ss.C @ np.linalg.solve(s * np.eye(ss.A.shape[0]) - ss.A, ss.B) + ss.D
        np.testing.assert_allclose(h[row, 0], r.transmissibility("head_vertical")[k], rtol=1e-8)
        np.testing.assert_allclose(h[force, 0], r.apparent_mass[k], rtol=1e-8)


def test_to_control_gives_a_named_state_space(system):
    control = pytest.importorskip("control")
    sys = system.to_control()
    assert isinstance(sys, control.StateSpace)
    assert sys.input_labels == ["seat_acc"]
    assert "head_vertical_acc" in sys.output_labels
    f = 4.0
    h = sys(2j * np.pi * f)
    i = sys.output_labels.index("head_vertical_acc")
    np.testing.assert_allclose(np.squeeze(h[i, 0]), system.frf([f]).transmissibility("head_vertical")[0],
                               rtol=1e-8)

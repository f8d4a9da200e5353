"""Models: loading, parameters, and the errors a model file can give."""

import pathlib

import numpy as np
import pytest

import bodyvib


def test_presets_load_and_assemble():
    names = bodyvib.presets()
    assert "seated7" in names and "seated7-on-cushion" in names
    for name in names:
        system = bodyvib.Model.load(name).assemble()
        assert system.M.shape == (system.n, system.n)


def test_parameters_are_the_paper_values(seated7):
    # The seed paper's Table 1 (as in the preset): head mass 8.92 kg.
    p = seated7.parameters
    assert p["m1"] == 8.92
    assert list(p)[:3] == ["m1", "m2", "m3"]


def test_with_parameters_changes_the_matrices(seated7):
    k1z = seated7.parameters["k1z"]
    base = seated7.assemble().K
    stiffer = seated7.with_parameters(k1z=2 * k1z)
    assert stiffer.parameters["k1z"] == 2 * k1z
    assert seated7.parameters["k1z"] == k1z  # the original is unchanged
    delta = stiffer.assemble().K - base
    # k1z enters K linearly: doubling it adds its own contribution once.
    again = seated7.with_parameters(k1z=3 * k1z).assemble().K - base
    np.testing.assert_allclose(again, 2 * delta, rtol=1e-12, atol=1e-6)
    assert np.abs(delta).max() > 0


def test_with_parameters_of_an_attached_model_by_prefix():
    seat = bodyvib.Model.load("seated7-on-cushion")
    changed = seat.with_parameters(**{"occupant.k1z": 1.3e5})
    assert changed.parameters["occupant.k1z"] == 1.3e5
    assert not np.allclose(changed.assemble().K, seat.assemble().K)


def test_parameter_names_include_the_attached_models():
    seat = bodyvib.Model.load("seated7-on-cushion")
    names = seat.parameter_names
    assert names[:3] == list(seat.parameters)[:3]
    assert "occupant.k1z" in names and "occupant.k1z" not in seat.parameters


def test_a_missing_path_says_so(tmp_path):
    with pytest.raises(bodyvib.ModelError, match=r"missing.toml: cannot read the file: no such file$"):
        bodyvib.Model.load(tmp_path / "missing.toml")


def test_unknown_parameter_is_a_value_error(seated7):
    with pytest.raises(ValueError, match=r"the model has no parameter `k9` \(parameters: m1, "):
        seated7.with_parameters(k9=1.0)


def test_non_finite_parameter_is_a_value_error(seated7):
    with pytest.raises(ValueError, match=r"parameter `k1z`: NaN is not a finite number"):
        seated7.with_parameters(k1z=float("nan"))


def test_a_parameter_must_be_a_number(seated7):
    with pytest.raises(ValueError, match="parameter `k1z`: the value must be a number"):
        seated7.with_parameters(k1z="stiff")


def test_model_error_carries_file_line_and_column(tmp_path):
    path = tmp_path / "bad.toml"
    bad_line = 'inertias = [{ value = 50, motion = "z + q" }]'
    path.write_text(f'format = "bodyvib-model/1"\ncoordinates = [{{ name = "z" }}]\n{bad_line}\n')
    column = bad_line.index("q") + 1  # 1-based, at the unknown name
    with pytest.raises(bodyvib.ModelError) as info:
        bodyvib.Model.load(path)
    e = info.value
    assert e.file == str(path)
    assert (e.line, e.column) == (3, column)
    assert e.entry == "inertias[1].motion"
    assert "`q`" in e.reason
    # The message is the command line's one line: FILE:LINE:COLUMN: ENTRY: REASON.
    assert str(e) == f"{path}:3:{column}: inertias[1].motion: {e.reason}"
    assert isinstance(e, bodyvib.Error)


def test_model_error_without_a_position():
    with pytest.raises(bodyvib.ModelError) as info:
        bodyvib.Model.load("no-such-model")
    e = info.value
    assert (e.line, e.column, e.entry) == (None, None, None)
    assert e.file == "no-such-model"
    assert "no such file, and no preset of that name (presets: seated7," in str(e)


def test_from_toml_and_load_agree(tmp_path, seated7):
    path = tmp_path / "copy.toml"
    path.write_text(seated7.text)
    a = bodyvib.Model.load(pathlib.Path(path)).assemble()
    b = bodyvib.Model.from_toml(seated7.text, "copy.toml").assemble()
    np.testing.assert_array_equal(a.K, b.K)
    np.testing.assert_array_equal(a.M, seated7.assemble().M)


def test_an_invalid_value_is_a_model_error_at_assembly(seated7):
    # A negative mass makes M indefinite: refused where the matrices are made.
    with pytest.raises(bodyvib.ModelError):
        seated7.with_parameters(m1=-8.92).assemble()

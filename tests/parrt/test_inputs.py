"""Bad input fails clearly: file, key, line, what was expected, nearest valid name; exit 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from parrt.parameters import load_tyre
from parrt.rig import RigCondition
from scenarios.cli import main
from toolbox.inputs import InputError

from .conftest import REFERENCE_TYRE


def edited(tmp_path: Path, old: str, new: str) -> Path:
    text = REFERENCE_TYRE.read_text()
    assert old in text
    path = tmp_path / "tyre.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def line_of(path: Path, fragment: str) -> int:
    return next(n for n, line in enumerate(path.read_text().splitlines(), 1) if fragment in line)


def test_unknown_key_names_file_key_line_and_nearest_name(tmp_path):
    path = edited(tmp_path, "  K_sy:", "  K_syy:")
    with pytest.raises(InputError) as error:
        load_tyre(path)
    message = str(error.value)
    assert str(path) in message
    assert f":{line_of(path, 'K_syy')}:" in message
    assert "structure.K_syy" in message
    assert error.value.suggestions[0] == "K_sy"


def test_negative_stiffness_names_parameter_and_bounds(tmp_path):
    path = edited(tmp_path, "  K_sx: 1.2e6", "  K_sx: -5.0")
    with pytest.raises(InputError) as error:
        load_tyre(path)
    assert "K_sx = -5" in str(error.value)
    assert "1000 <= K_sx <= 1e+08" in str(error.value)
    assert error.value.line == line_of(path, "K_sx: -5.0")


def test_negative_friction_coefficient_is_refused(tmp_path):
    path = edited(tmp_path, "  mu_0: 0.90", "  mu_0: -0.1")
    with pytest.raises(InputError, match=r"mu_0 = -0.1 is outside its bounds"):
        load_tyre(path)


def test_unknown_law_lists_the_known_ones(tmp_path):
    path = edited(tmp_path, "model: savkoor", "model: savkor")
    with pytest.raises(InputError) as error:
        load_tyre(path)
    assert "coulomb" in str(error.value) and "huemer" in str(error.value)
    assert error.value.suggestions == ["savkoor"]


def test_missing_parameter_is_an_error_not_a_default(tmp_path):
    path = edited(tmp_path, "  tan_delta: 0.20", "")
    with pytest.raises(InputError, match="compound.tan_delta"):
        load_tyre(path)


def test_changing_an_unknown_parameter_raises(reference_tyre):
    with pytest.raises(InputError) as error:
        reference_tyre.replace(E_prim=1e6)
    assert error.value.suggestions[0] == "E_prime"


@pytest.mark.parametrize("fz", [0.0, -100.0])
def test_rig_refuses_non_positive_load(fz):
    with pytest.raises(InputError, match="Fz > 0"):
        RigCondition(20.0, 0.0, 0.0, 0.0, fz)


def test_command_exits_2_and_writes_nothing(tmp_path, capsys):
    path = edited(tmp_path, "  K_sy:", "  K_syy:")
    out = tmp_path / "out"
    assert main(["testrig", str(path), "-o", str(out)]) == 2
    assert "did you mean 'K_sy'" in capsys.readouterr().err
    assert not out.exists()


def test_command_refuses_non_positive_rig_load(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["testrig", str(REFERENCE_TYRE), "-o", str(out), "--loads", "4500,0"]) == 2
    assert "Fz > 0 N" in capsys.readouterr().err
    assert not out.exists()


# nonsense that passes each parameter's own bounds: refused with the reason
@pytest.mark.parametrize(("old", "new", "key", "fragment"), [
    ("  mu_m: 1.20", "  mu_m: 0.5", "friction.mu_m", "mu_m >= mu_0"),
    # 2.6e10 times seed 000's measured wear rate, and none at all
    ("  k_w: 3.855e-11", "  k_w: 1.0", "wear.k_w", "times the measured"),
    ("  k_w: 3.855e-11", "  k_w: 0", "wear.k_w", "model: none"),
    ("  lateral_rows: 20", "  lateral_rows: .nan", "grid.lateral_rows", "a finite number"),
    ("  lateral_rows: 20", "  lateral_rows: .inf", "grid.lateral_rows", "a finite number"),
    ("  trailing_substeps: 1", "  trailing_substeps: 1" + "0" * 400, "grid.trailing_substeps",
     "a finite number"),
])
def test_implausible_combinations_name_key_line_and_reason(tmp_path, old, new, key, fragment):
    path = edited(tmp_path, old, new)
    with pytest.raises(InputError) as error:
        load_tyre(path)
    assert error.value.key == key
    assert error.value.line == line_of(path, new.strip()[:12])
    assert fragment in str(error.value)


def test_wear_band_is_two_decades_around_the_measured_rate_at_the_reference_power(tmp_path):
    # seed 000's Table 6 by hand: 7.783e-5 mm2/N with w in N/(mm s) -> SI, at 1e5 W/m2
    k_w = 7.783e-5 * 1e-3 * (1e-3) ** 1.1017  # mm/s per (N/(mm s))**a_w -> m/s per (W/m2)**a_w
    measured = k_w * 1e5 ** 1.1017
    for factor, accepted in ((99.0, True), (101.0, False), (1 / 99.0, True), (1 / 101.0, False)):
        path = edited(tmp_path, "  k_w: 3.855e-11", f"  k_w: {k_w * factor:.6e}")
        if accepted:
            assert load_tyre(path).wear.values["k_w"] * 1e5 ** 1.1017 == pytest.approx(
                measured * factor, rel=1e-3)
        else:
            with pytest.raises(InputError, match="times the measured"):
                load_tyre(path)


def test_file_that_is_not_utf8_or_not_a_mapping_is_named_with_its_line(tmp_path):
    path = tmp_path / "tyre.yaml"
    path.write_bytes(REFERENCE_TYRE.read_bytes().replace(b"name: reference", b"name: r\xe9f", 1))
    with pytest.raises(InputError, match=r"byte 0xe9 .* not UTF-8") as error:
        load_tyre(path)
    assert error.value.line == line_of(REFERENCE_TYRE, "name: reference")
    path.write_text("- structure\n- compound\n")
    with pytest.raises(InputError, match="holds a list at the top level"):
        load_tyre(path)
    path.write_text("42\n")
    with pytest.raises(InputError, match="holds a number at the top level"):
        load_tyre(path)

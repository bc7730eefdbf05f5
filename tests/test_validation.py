"""Every bad input is refused clearly, at the API and at the command line (issue 8, item 1).

API: :class:`ValueError` (``lipsl.model.validation.InputError``) with one line that names the
parameter. CLI: exit status 2, exactly one line on stderr, no traceback, for every command
that ``lipsl --help`` lists (discovered at run time, so commands added later are covered).
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys

import numpy as np
import pytest

import lipsl
from lipsl import Body, LiftoffState, solve_swing
from lipsl.cli import PARAMETER_NAMES_IN_ERRORS, build_parser, main
from lipsl.cli._common import finite_float

POSITIVE = [
    "pelvis_height",
    "body_mass",
    "foot_mass",
    "gravity",
    "min_duration",
    "max_duration",
    "max_step_length",
    "max_torque",
]
FINITE = ["v0", "x0", "swing_x0", "swing_v0"]


def _one_line(exc: BaseException) -> str:
    msg = str(exc)
    assert msg and "\n" not in msg, msg
    return msg


# -- API: lipsl.predict ----------------------------------------------------------------
@pytest.mark.parametrize("name", POSITIVE)
@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf, -math.inf])
def test_predict_refuses_non_positive_or_non_finite(name, bad):
    kwargs = {"foot_mass": 0.5} if name == "body_mass" and bad > 0 else {}
    with pytest.raises(ValueError) as err:
        lipsl.predict(0.4, **{name: bad}, **kwargs)
    assert name in _one_line(err.value)


@pytest.mark.parametrize("name", FINITE)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_predict_refuses_non_finite_state(name, bad):
    with pytest.raises(ValueError) as err:
        lipsl.predict(**{"v0": 0.4, name: bad})
    assert name in _one_line(err.value)


@pytest.mark.parametrize("name", POSITIVE + FINITE)
def test_predict_refuses_nan_inside_an_array(name):
    value = np.array([1.0, np.nan, 0.5]) if name in POSITIVE else np.array([0.1, np.nan])
    kwargs = {"v0": 0.4, name: value}
    with pytest.raises(ValueError) as err:
        lipsl.predict(**kwargs)
    assert name in _one_line(err.value)


@pytest.mark.parametrize("bad", ["fast", None, True, [0.1, "a"], {"v": 1}])
def test_predict_refuses_non_numbers(bad):
    with pytest.raises(ValueError) as err:
        lipsl.predict(bad)
    assert "v0" in _one_line(err.value)


@pytest.mark.parametrize("foot, body", [(70.0, 70.0), (80.0, 70.0), ([1.0, 75.0], 70.0)])
def test_predict_refuses_foot_mass_not_below_body_mass(foot, body):
    with pytest.raises(ValueError) as err:
        lipsl.predict(0.4, foot_mass=foot, body_mass=body)
    msg = _one_line(err.value)
    assert "foot_mass" in msg and "body_mass" in msg


def test_predict_refuses_min_above_max_duration():
    with pytest.raises(ValueError) as err:
        lipsl.predict(0.4, min_duration=0.8, max_duration=0.5)
    msg = _one_line(err.value)
    assert "min_duration" in msg and "max_duration" in msg
    with pytest.raises(ValueError):
        lipsl.predict([0.4, 0.5], min_duration=[0.2, 0.9], max_duration=0.8)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"pelvis_height": 1e-320}, "pelvis_height"),  # omega0 = sqrt(g / z0) overflows
        ({"min_duration": 250.0, "max_duration": 250.0}, "min_duration"),  # e^(omega0 T)
        ({"min_duration": 1e308, "max_duration": 1e308}, "min_duration"),
        ({"v0": 10**400}, "v0"),  # an int beyond the float range
    ],
)
def test_predict_refuses_values_outside_the_float_range(kwargs, name):
    with pytest.raises(ValueError) as err:
        lipsl.predict(**{"v0": 0.4, **kwargs})
    assert name in _one_line(err.value)


def test_long_durations_are_capped_where_the_cost_overflows():
    # beyond omega0 T = 700 nothing is representable; a huge max_duration changes nothing
    ref = lipsl.predict(0.4)
    for kw in ({"max_duration": 1e308}, {"max_duration": 1e308, "cop_front": 0.1}):
        p = lipsl.predict(0.4, **kw)
        q = lipsl.predict(0.4, **{**kw, "max_duration": 1.2})
        assert p.step_duration == pytest.approx(q.step_duration, rel=1e-9)
        assert p.inputs["max_duration"] == 1e308
    assert lipsl.predict(0.4, max_duration=1e308).step_duration == ref.step_duration
    # a two-step plan over a long duration range (non-finite systems are skipped)
    a = lipsl.predict(1.0, max_steps=2, max_step_length=0.4)
    b = lipsl.predict(1.0, max_steps=2, max_step_length=0.4, max_duration=60.0)
    assert b.feasible and b.cost == pytest.approx(a.cost, rel=1e-6)


def test_an_answer_beyond_the_float_range_is_infeasible_with_a_reason():
    # omega0 * 150 s ~ 488: the landing point fits a float, the cost (~ e^(2 Theta)) does not
    p = lipsl.predict([0.4, 0.5], min_duration=150.0, max_duration=150.0)
    assert not p.feasible.any()
    assert np.isnan(p.cost).all() and np.isnan(p.step_position).all()
    assert all("float range" in r and "min_duration" in r for r in p.reason)


@pytest.mark.parametrize(
    "name, value",
    [
        ("trajectory", "spline"),
        ("trajectory", "Optimal"),
        ("trajectory", None),
        ("touchdown_velocity", "zeroo"),
        ("touchdown_velocity", 0),
    ],
)
def test_predict_refuses_unknown_names(name, value):
    with pytest.raises(ValueError) as err:
        lipsl.predict(0.4, **{name: value})
    assert name in _one_line(err.value)


def test_predict_refuses_mismatched_shapes():
    with pytest.raises(ValueError) as err:
        lipsl.predict(np.zeros(3) + 0.4, x0=np.zeros(2))
    msg = _one_line(err.value)
    assert "shape" in msg


def test_predict_refuses_unknown_keyword():
    # Python raises TypeError for an unknown keyword of a function with a fixed signature;
    # the issue asks for ValueError (see the report). Both must name the keyword.
    with pytest.raises((TypeError, ValueError)) as err:
        lipsl.predict(0.4, pelvis_hieght=0.9)
    assert "pelvis_hieght" in _one_line(err.value)


def test_predict_never_returns_a_silent_nan_where_a_step_exists():
    p = lipsl.predict(np.linspace(-3, 3, 13), max_step_length=0.8, max_torque=40.0)
    for rec in p.records():
        if rec["feasible"] and rec["step_needed"]:
            assert all(rec[k] is not None for k in ("step_duration", "step_position", "cost"))
        else:
            assert rec["reason"]


# -- API: Body, LiftoffState, solve_swing ------------------------------------------------
@pytest.mark.parametrize("name", ["pelvis_height", "body_mass", "foot_mass", "gravity"])
@pytest.mark.parametrize("bad", [0.0, -2.0, math.nan, math.inf, "x", None])
def test_body_refuses_bad_numbers(name, bad):
    kwargs = dict(pelvis_height=0.9, body_mass=70.0, foot_mass=1.0, gravity=9.81)
    kwargs[name] = bad
    with pytest.raises(ValueError) as err:
        Body(**kwargs)
    assert name in _one_line(err.value)


def test_body_refuses_foot_mass_not_below_body_mass():
    with pytest.raises(ValueError) as err:
        Body(pelvis_height=0.9, body_mass=1.0, foot_mass=1.0)
    assert "foot_mass" in _one_line(err.value)


@pytest.mark.parametrize(
    "name", ["pelvis_position", "pelvis_velocity", "swing_position", "swing_velocity"]
)
@pytest.mark.parametrize("bad", [math.nan, -math.inf, "fast", [0.1, 0.2]])
def test_liftoff_refuses_bad_numbers(name, bad):
    kwargs = dict(pelvis_position=0.0, pelvis_velocity=0.4)
    kwargs[name] = bad
    with pytest.raises(ValueError) as err:
        LiftoffState(**kwargs)
    assert name in _one_line(err.value)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"duration": 0.0}, "duration"),
        ({"duration": -0.5}, "duration"),
        ({"duration": math.nan}, "duration"),
        ({"duration": math.inf}, "duration"),
        ({"landing": math.nan}, "landing"),
        ({"landing": math.inf}, "landing"),
        ({"trajectory": "linear"}, "trajectory"),
        ({"touchdown_velocity": "any"}, "touchdown_velocity"),
        ({"max_torque": 0.0}, "max_torque"),
        ({"max_torque": math.nan}, "max_torque"),
    ],
)
def test_solve_swing_refuses_bad_input(kwargs, name):
    args = {"duration": 0.5, **kwargs}
    with pytest.raises(ValueError) as err:
        solve_swing(Body.default(), LiftoffState(0.0, 0.4), **args)
    assert name in _one_line(err.value)


@pytest.mark.parametrize("body, lift", [(None, LiftoffState(0, 0.4)), (Body.default(), (0, 0.4))])
def test_solve_swing_refuses_wrong_types(body, lift):
    with pytest.raises(ValueError) as err:
        solve_swing(body, lift, 0.5)
    _one_line(err.value)


# -- CLI -----------------------------------------------------------------------------------
def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


COMMANDS = sorted(_subparsers())
#: Options whose value must be strictly positive wherever a command declares them.
POSITIVE_OPTIONS = {
    "--pelvis-height",
    "--body-mass",
    "--foot-mass",
    "--gravity",
    "--min-duration",
    "--max-duration",
    "--max-step-length",
    "--max-torque",
    "--min-step-time",
    "--step-time",
    "--cutoff",
    "--rest-speed",
    "--swing-speed",
    "--min-swing-time",
}


def _float_options(command: str) -> list[str]:
    sub = _subparsers()[command]
    return sorted(  # the option's own name; deprecated aliases are tested on their own
        a.option_strings[0]
        for a in sub._actions
        if a.option_strings
        and a.type in (float, finite_float)
        and a.nargs in (None, "?")
        and a.help != argparse.SUPPRESS
    )


@pytest.fixture(scope="module")
def base_args(tmp_path_factory) -> dict[str, list[str]]:
    """Valid arguments for each command, so that the bad option is the only error."""
    tmp = tmp_path_factory.mktemp("cli")
    base: dict[str, list[str]] = {c: [] for c in COMMANDS}
    base["capturability"] = ["--min-duration", "0.3", "--max-step-length", "0.8"]
    base["reproduce"] = ["--out", str(tmp / "repro"), "--fast", "--quiet"]
    base["worker"] = ["status"]  # its action, so that the bad option is the only error
    if "extract" in base:
        try:
            from _c3d_factory import make_trial, write_csv
        except ImportError:  # pragma: no cover
            pass
        else:
            base["extract"] = [str(write_csv(tmp / "trial.csv", make_trial(seed=3)))]
    if "validate" in base:
        table = tmp / "trials.csv"
        table.write_text(
            "subject,trial,body_mass,pelvis_height,pelvis_v0,step_position,step_duration\n"
            "A,1,70,0.92,0.25,0.40,0.42\nA,2,70,0.92,0.35,0.55,0.43\n"
        )
        base["validate"] = [str(table)]
    return base


def _run_cli(argv, capsys):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.err


def _assert_refused(code, err, argv, name=None):
    lines = err.strip("\n").splitlines()
    assert code == 2, (argv, code, err)
    assert len(lines) == 1, (argv, err)
    assert "Traceback" not in err
    if name is not None:
        names = {name, name.replace("-", "_"), *_ALIASES.get(name, ())}
        assert any(n in lines[0] for n in names), (argv, err)


#: Library parameter names accepted in place of an option's name (the message names the
#: parameter of the API the option feeds, e.g. ``LiftoffState.pelvis_velocity``).
_ALIASES = {"v0": ("pelvis_velocity",), "x0": ("pelvis_position",)}


def test_cli_lists_the_known_commands():
    assert "predict" in COMMANDS


@pytest.mark.parametrize("command", COMMANDS)
def test_cli_unknown_option(command, base_args, capsys):
    argv = [command, *base_args[command], "--no-such-option", "1"]
    code, err = _run_cli(argv, capsys)
    _assert_refused(code, err, argv, "--no-such-option")


def _bad_value_cases():
    cases = []
    for command in COMMANDS:
        for opt in _float_options(command):
            values = ["nan", "not-a-number"]
            if opt in POSITIVE_OPTIONS:
                values += ["-1", "0", "inf"]
            for value in values:
                cases.append(pytest.param(command, opt, value))
    return cases


@pytest.mark.parametrize("command, option, value", _bad_value_cases())
def test_cli_bad_number(command, option, value, base_args, capsys):
    argv = [command, *base_args[command], option, value]
    code, err = _run_cli(argv, capsys)
    _assert_refused(code, err, argv, option.lstrip("-"))


def _choice_cases():
    cases = []
    for command, sub in _subparsers().items():
        for a in sub._actions:
            if a.option_strings and a.choices:
                cases.append((command, a.option_strings[-1]))
    return cases


@pytest.mark.parametrize("command, option", _choice_cases())
def test_cli_unknown_choice(command, option, base_args, capsys):
    argv = [command, *base_args[command], option, "no-such-choice"]
    code, err = _run_cli(argv, capsys)
    _assert_refused(code, err, argv, option.lstrip("-"))


@pytest.mark.parametrize("command", [c for c in COMMANDS if "--foot-mass" in _float_options(c)])
def test_cli_foot_mass_not_below_body_mass(command, base_args, capsys):
    argv = [command, *base_args[command], "--foot-mass", "80", "--body-mass", "70"]
    code, err = _run_cli(argv, capsys)
    _assert_refused(code, err, argv)
    if command in PARAMETER_NAMES_IN_ERRORS:  # (moving to flag names)
        assert "foot_mass" in err
    else:
        assert "--foot-mass must be below --body-mass" in err  # the flags typed, not API names


@pytest.mark.parametrize(
    "command",
    [c for c in COMMANDS if {"--min-duration", "--max-duration"} <= set(_float_options(c))],
)
def test_cli_min_duration_above_max(command, base_args, capsys):
    argv = [command, *base_args[command], "--min-duration", "1.0", "--max-duration", "0.5"]
    code, err = _run_cli(argv, capsys)
    _assert_refused(code, err, argv)
    if command in PARAMETER_NAMES_IN_ERRORS:  # (moving to flag names)
        assert "min_duration" in err and "max_duration" in err
    else:
        assert "--min-duration" in err and "--max-duration" in err


@pytest.mark.parametrize("command", [c for c in ("extract", "validate") if c in COMMANDS])
def test_cli_missing_or_corrupt_input_file(command, tmp_path, capsys):
    for path in (tmp_path / "missing.csv", tmp_path / "junk.c3d"):
        if path.suffix == ".c3d":
            path.write_bytes(b"\x00\x01garbage" * 10)
        argv = [command, str(path)]
        code, err = _run_cli(argv, capsys)
        _assert_refused(code, err, argv)


def test_cli_subprocess_exit_status_and_single_line():
    # the real interpreter: exit status 2, one stderr line, no traceback
    for argv in (
        ["predict", "--pelvis-height", "-1"],
        ["predict", "--v0", "nan"],
        ["predict", "--frobnicate"],
        ["no-such-command"],
    ):
        res = subprocess.run(
            [sys.executable, "-m", "lipsl.cli", *argv],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert res.returncode == 2, (argv, res.stderr)
        assert len(res.stderr.strip().splitlines()) == 1, (argv, res.stderr)
        assert "Traceback" not in res.stderr


# -- API: every other public entry point ---------------------------------------------------
def _public_calls():
    """(function name, positional args, keyword args, {parameter: positive?}) of valid calls."""
    body, lift = Body.default(), LiftoffState(0.0, 0.5)
    pos, fin = True, False
    calls = [
        ("capture_point_step", (body, lift, 0.3), {}, {"step_time": pos, "max_step_length": pos}),
        ("xcom_step", (body, lift, 0.3), {}, {"step_time": pos, "offset": fin}),
        (
            "steps_to_capture",
            (body, lift, 0.3),
            {"max_step_length": 0.8},
            {"min_step_time": pos, "max_step_length": pos},
        ),
        (
            "capture_region_radii",
            (),
            dict(pelvis_height=0.9, min_step_time=0.3, max_step_length=0.8, cop_reach=0.0, steps=3),
            {"pelvis_height": pos, "min_step_time": pos, "max_step_length": pos, "gravity": pos},
        ),
        (
            "dcm_step_timing",
            (body, lift),
            {},
            {"min_duration": pos, "max_duration": pos, "nominal_step_position": fin},
        ),
        (
            "recovery_plan",
            (2, 0.8),
            {},
            {"v0": fin, "x0": fin, "min_duration": pos, "max_duration": pos},
        ),
        (
            "compare_models",
            (0.4,),
            {},
            {
                "v0": fin,
                "pelvis_height": pos,
                "body_mass": pos,
                "min_duration": pos,
                "max_duration": pos,
                "xcom_offset": fin,
            },
        ),
        (
            "predict",
            (0.6,),
            {"cop_front": 0.05, "cop_back": 0.03},
            {"cop_front": fin, "cop_back": fin},
        ),
        (
            "predict",
            (),
            {"pull_force": 80.0, "pull_duration": 0.1, "reaction_time": 0.2},
            {"pull_force": fin, "pull_duration": pos, "reaction_time": fin, "pull_onset": fin},
        ),
    ]
    return calls  # a renamed function fails here, with its refusal tests, instead of vanishing


def _public_cases():
    cases = []
    for name, args, kwargs, params in _public_calls():
        for param, positive in params.items():
            for bad in [math.nan, math.inf] + ([-1.0] if positive else []):
                cases.append(
                    pytest.param(name, args, kwargs, param, bad, id=f"{name}-{param}-{bad}")
                )
    return cases


def test_public_calls_are_valid():
    for name, args, kwargs, _ in _public_calls():
        getattr(lipsl, name)(*args, **kwargs)


@pytest.mark.parametrize("name, args, kwargs, param, bad", _public_cases())
def test_public_entry_refuses_bad_numbers(name, args, kwargs, param, bad):
    import inspect

    func = getattr(lipsl, name)
    if param in inspect.signature(func).parameters:
        bound = inspect.signature(func).bind_partial(*args, **kwargs)
        bound.arguments[param] = bad
        args, kwargs = bound.args, bound.kwargs
    else:  # an option passed on through **options (compare_models -> lipsl.predict)
        kwargs = {**kwargs, param: bad}
    with pytest.raises(ValueError) as err:
        func(*args, **kwargs)
    msg = _one_line(err.value)
    assert param in msg or param.replace("_", " ") in msg, msg

"""``lipsl explore``: the JSON API against the CLI, its safety rules, the curves' physics."""

import http.client
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from urllib.parse import urlencode

import numpy as np
import pytest
from scipy.integrate import simpson

from lipsl.cli import _api, main
from lipsl.cli._server import MAX_QUERY, make_server

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def server():
    srv = make_server("127.0.0.1", 0)
    thread = threading.Thread(target=srv.serve_forever, daemon=True)
    thread.start()
    yield srv
    srv.shutdown()
    srv.server_close()


def request(server, path, method="GET"):
    """Send ``path`` as it is (no client-side normalisation) and return (status, bytes)."""
    conn = http.client.HTTPConnection("127.0.0.1", server.server_address[1], timeout=30)
    try:
        conn.putrequest(method, path, skip_host=False, skip_accept_encoding=True)
        conn.endheaders()
        resp = conn.getresponse()
        return resp.status, resp.read()
    finally:
        conn.close()


def get_json(server, path):
    status, body = request(server, path)
    return status, json.loads(body)


def cli_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def cli_error(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    return err


def to_query(options):
    """``{"v0": 0.4, "json": True}`` -> query; also the CLI's argv."""
    query, argv = {}, []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if isinstance(value, list):
            query[key] = ",".join(str(v) for v in value)
            argv += [flag, *(str(v) for v in value)]
        else:
            query[key] = str(value)
            argv += [flag, str(value)]
    return urlencode(query), argv


PREDICT_CASES = [
    {},
    {"v0": 0.4},
    {"v0": -0.73, "x0": 0.04, "swing_x0": -0.12, "swing_v0": 0.3, "pelvis_height": 0.85},
    {"v0": 0.6, "trajectory": "cubic", "touchdown_velocity": "free", "body_mass": 55},
    {"v0": 0.9, "max_torque": 25},
    {"v0": 1.5, "max_step_length": 0.3},
    {"v0": 0.6, "cop_front": 0.1, "cop_back": 0.05},
    {"v0": 1.0, "max_step_length": 0.45, "max_steps": 2},
    {"pull_force": 80, "pull_duration": 0.4, "reaction_time": 0.15},
    {"v0": 0.0},
    {"v0": 0.3, "vy0": -0.25, "swing_y0": -0.2, "min_step_width": 0.05},
    {"v0": 0.3, "vy0": 0.25, "min_step_width": 0.05, "swing_side": "right"},
]

COMPARE_CASES = [
    {},
    {"v0": -0.5, "step_time": 0.3, "xcom_offset": 0.02, "cop_reach": 0.05},
    {"v0": 0.8, "max_step_length": 0.5, "dcm_weights": [1, 5, 100], "solver": "scipy"},
    {"v0": 0.3, "vy0": -0.25, "swing_y0": -0.2, "min_step_width": 0.05, "xcom_offset_y": 0.02},
]


def assert_same_fields(api, cli):
    assert list(api) == list(cli)
    for key in cli:
        assert api[key] == cli[key], key


@pytest.mark.parametrize("options", PREDICT_CASES)
def test_predict_equals_cli_json(server, capsys, options):
    query, argv = to_query(options)
    status, api = get_json(server, "/api/predict?" + query)
    assert status == 200
    assert_same_fields(api, cli_json(capsys, ["predict", *argv, "--json"]))


@pytest.mark.parametrize("options", COMPARE_CASES)
def test_compare_equals_cli_json(server, capsys, options):
    query, argv = to_query(options)
    status, api = get_json(server, "/api/compare?" + query)
    assert status == 200
    cli = cli_json(capsys, ["compare", *argv, "--json"])
    assert list(api) == list(cli) == ["models", "inputs"]
    assert_same_fields(api["inputs"], cli["inputs"])
    assert list(api["models"]) == list(cli["models"])
    for name in cli["models"]:
        assert_same_fields(api["models"][name], cli["models"][name])


def test_predict_equals_installed_cli_in_another_process(server):
    status, api = get_json(server, "/api/predict?v0=0.37&swing_x0=-0.05")
    out = subprocess.run(
        [sys.executable, "-m", "lipsl.cli", "predict", "--v0", "0.37", "--swing-x0", "-0.05"]
        + ["--json"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert status == 200
    assert_same_fields(api, json.loads(out))


def test_keys_with_dashes_and_flags_of_other_spellings(server):
    a = get_json(server, "/api/predict?swing-x0=0.1&v0=0.5")[1]
    b = get_json(server, "/api/predict?swing_x0=0.1&v0=0.5")[1]
    assert a == b
    assert a["inputs"]["swing_x0"] == 0.1


BAD = [
    ({"v0": "abc"}, ["--v0", "abc"]),
    ({"v0": "nan"}, ["--v0", "nan"]),
    ({"foot_mass": "80"}, ["--foot-mass", "80"]),
    ({"pelvis_height": "-1"}, ["--pelvis-height", "-1"]),
    ({"min_duration": "1.5"}, ["--min-duration", "1.5"]),
    ({"trajectory": "spline"}, ["--trajectory", "spline"]),
    ({"max_steps": "two"}, ["--max-steps", "two"]),
    ({"nope": "1"}, ["--nope", "1"]),
    ({"pull_force": "80"}, ["--pull-force", "80"]),
    ({"max_torque": "20", "max_steps": "3"}, ["--max-torque", "20", "--max-steps", "3"]),
]


@pytest.mark.parametrize(("query", "argv"), BAD)
def test_bad_input_is_400_with_the_cli_line(server, capsys, query, argv):
    status, body = get_json(server, "/api/predict?" + urlencode(query))
    assert status == 400
    assert list(body) == ["error"]
    assert body["error"] == cli_error(capsys, ["predict", *argv])


def test_bad_compare_input_is_the_cli_line(server, capsys):
    status, body = get_json(server, "/api/compare?dcm_weights=1,2")
    assert status == 400
    assert body["error"] == cli_error(capsys, ["compare", "--dcm-weights", "1", "2"])


@pytest.mark.parametrize(
    "query",
    ["plot=out.png", "plo=out.png", "json=1", "csv=x.csv", "help=1", "h=1", "v0_min=0", "points=3"],
)
def test_file_and_output_options_are_refused(server, tmp_path, query):
    cwd = os.getcwd()
    status, body = get_json(server, "/api/compare?" + query)
    assert status == 400
    assert "\n" not in body["error"] and body["error"].startswith("lipsl")
    assert not Path(cwd, "out.png").exists()


def test_flags_and_repeated_keys(server):
    # a repeated key acts as a repeated option (the last wins, as on the command line)
    assert get_json(server, "/api/predict?v0=0.2&v0=0.5")[1]["inputs"]["v0"] == 0.5


@pytest.mark.parametrize(
    "path",
    [
        "/../pyproject.toml",
        "/static/../../x",
        "/static/../../../pyproject.toml",
        "/static/%2e%2e/%2e%2e/pyproject.toml",
        "/%2e%2e/%2e%2e/pyproject.toml",
        "/static/..%2f..%2fpyproject.toml",
        "/static/%2E%2E%2F__init__.py",
        "/static/../_server.py",
        "/static/",
        "/static",
        "/static/app.js/../../_api.py",
        "//etc/passwd",
        "/static/index.html%00.js",
        "/api",
        "/api/",
        "/api/predict/../../pyproject.toml",
        "/README.md",
        "/favicon.ico",
        "/nothing",
    ],
)
def test_unknown_and_traversal_paths_are_404(server, path):
    status, body = request(server, path)
    assert status == 404
    assert json.loads(body) == {"error": "not found"}


def test_page_and_static_files(server):
    status, page = request(server, "/")
    assert status == 200 and b"<title>lipsl explore" in page
    for name in ("app.js", "charts.js", "views.js", "style.css"):
        status, body = request(server, f"/static/{name}")
        assert status == 200 and len(body) > 100
        assert f"/static/{name}".encode() in page
    # the page's own state is in its query: a shared link loads the page
    assert request(server, "/?v0=0.7&max_step_length=0.6")[0] == 200
    status, body = request(server, "/static/app.js", method="HEAD")
    assert status == 200 and body == b""


def test_query_size_is_bounded(server):
    status, body = get_json(server, "/api/predict?v0=0.4&" + "x" * MAX_QUERY)
    assert status == 414
    many = "&".join(["v0=0.4"] * 65)
    status, body = get_json(server, "/api/predict?" + many)
    assert status == 400 and "query parameters" in body["error"]


def test_other_methods_are_refused(server):
    status, _ = request(server, "/api/predict?v0=0.4", method="POST")
    assert status == 501


def test_options_list_the_parsers_options(server):
    status, body = get_json(server, "/api/options")
    assert status == 200
    help_text = subprocess.run(
        [sys.executable, "-m", "lipsl.cli", "predict", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    words = (w.rstrip(",") for w in help_text.split())
    cli_flags = {w for w in words if re.fullmatch(r"--[a-z0-9-]+", w)}
    served = {o["flag"] for o in body["commands"]["predict"]}
    assert served == cli_flags - {"--help", "--json"}
    v0 = next(o for o in body["commands"]["predict"] if o["key"] == "v0")
    assert v0["default"] == 0.4 and v0["unit"] == "m/s" and v0["kind"] == "number"
    steps = next(o for o in body["commands"]["predict"] if o["key"] == "max_steps")
    assert steps["kind"] == "integer" and steps["default"] == 1
    weights = next(o for o in body["commands"]["compare"] if o["key"] == "dcm_weights")
    assert weights["kind"] == "numbers" and weights["nargs"] == 3
    assert get_json(server, "/api/options?x=1")[0] == 400


def test_eight_threads_fifty_requests_each(server):
    v0 = np.round(np.linspace(-1.2, 1.2, 400), 6)
    # the serial answer of the same route (the CLI's JSON: lipsl.predict's object in the
    # CLI's gait vocabulary, with the body as typed; tests/test_cli_predict.py ties the two)
    expected = {float(v): _api.query_result("predict", [("v0", repr(float(v)))]) for v in v0}

    def worker(k):
        conn = http.client.HTTPConnection("127.0.0.1", server.server_address[1], timeout=60)
        bad = []
        for v in v0[k::8]:
            conn.request("GET", f"/api/predict?v0={float(v)!r}")
            resp = conn.getresponse()
            got = json.loads(resp.read())
            want = json.loads(json.dumps(expected[float(v)]))
            if resp.status != 200 or got != want:
                bad.append(float(v))
        conn.close()
        return bad

    with ThreadPoolExecutor(8) as pool:
        results = list(pool.map(worker, range(8)))
    assert sum(len(v0[k::8]) for k in range(8)) == 400
    assert results == [[]] * 8


# -- the curves: J(T) and the histories against the prediction (physics) ---------------

CURVE_CASES = [
    {"v0": 0.4},
    {"v0": -0.8, "x0": 0.03, "swing_x0": 0.1, "swing_v0": -0.2},
    {"v0": 0.5, "trajectory": "quintic"},
    {"v0": 0.7, "touchdown_velocity": "free"},
    {"v0": 0.9, "max_torque": 25},
    {"v0": 0.6, "cop_front": 0.1, "cop_back": 0.05},
    {"v0": 1.2, "max_step_length": 0.9},
    {"pull_force": 80, "pull_duration": 0.4, "reaction_time": 0.15},
]
#: Cases with the frontal plane (SPEC "3D").
LATERAL_CASES = [
    {"v0": 0.3, "vy0": -0.25, "swing_y0": -0.2, "min_step_width": 0.05},
    {
        "v0": -0.4,
        "vy0": 0.3,
        "y0": 0.02,
        "swing_side": "left",
        "swing_vy0": 0.1,
        "max_step_width": 0.6,
    },  # fmt: skip
    {
        "v0": 0.3,
        "vy0": -0.25,
        "swing_y0": -0.2,
        "min_step_width": 0.05,
        "cop_front": 0.1,
        "cop_back": 0.05,
        "cop_medial": 0.02,
        "cop_lateral": 0.04,
    },  # fmt: skip
    {
        "pull_force": 80,
        "pull_force_y": -40,
        "pull_duration": 0.4,
        "reaction_time": 0.15,
        "swing_y0": -0.2,
        "min_step_width": 0.05,
    },  # fmt: skip
]


@pytest.mark.parametrize("options", CURVE_CASES + LATERAL_CASES)
def test_cost_curve_minimum_is_the_prediction(server, options):
    status, c = get_json(server, "/api/curves?" + to_query(options)[0])
    assert status == 200
    p = c["prediction"]
    assert p == get_json(server, "/api/predict?" + to_query(options)[0])[1]
    curve = c["cost_curve"]
    assert curve["optimum"] == {"duration": p["step_duration"], "cost": p["cost"]}
    k = curve["duration"].index(p["step_duration"])
    assert curve["cost"][k] == pytest.approx(p["cost"], rel=1e-7)
    # no sampled duration is cheaper than the predicted global optimum
    feasible = [j for j in curve["cost"] if j is not None]
    assert min(feasible) >= p["cost"] * (1 - 1e-7)
    assert curve["duration"][0] == p["inputs"]["min_duration"]
    assert curve["duration"][-1] == p["inputs"]["max_duration"]


@pytest.mark.parametrize("options", CURVE_CASES)
def test_histories_land_where_predicted(server, options):
    c = get_json(server, "/api/curves?" + to_query(options)[0])[1]
    p = c["prediction"]
    (step,) = c["steps"]
    t = np.asarray(step["time"])
    assert t[0] == 0 and t[-1] == pytest.approx(p["step_duration"], rel=1e-12)
    assert step["swing_position"][0] == pytest.approx(p["inputs"]["swing_x0"], abs=1e-9)
    assert step["swing_position"][-1] == pytest.approx(p["step_position"], abs=1e-7)
    if p["inputs"]["touchdown_velocity"] == "zero":
        assert step["swing_velocity"][-1] == pytest.approx(0.0, abs=1e-6)
    # the torque history's integral of tau^2 is the predicted cost
    assert simpson(np.square(step["torque"]), x=t) == pytest.approx(p["cost"], rel=2e-5)
    assert max(map(abs, step["torque"])) <= p["peak_torque"] * (1 + 1e-9)
    if "cop_front" not in p["inputs"]:
        xi = step["capture_point"][-1]
        assert xi == pytest.approx(p["capture_point_at_touchdown"], abs=1e-9)


@pytest.mark.parametrize("options", LATERAL_CASES)
def test_lateral_histories_and_costs_per_plane(server, options):
    c = get_json(server, "/api/curves?" + to_query(options)[0])[1]
    p = c["prediction"]
    (step,) = c["steps"]
    t = np.asarray(step["time"])
    assert step["swing_position_y"][0] == pytest.approx(p["inputs"]["swing_y0"], abs=1e-9)
    assert step["swing_position_y"][-1] == pytest.approx(p["step_position_y"], abs=1e-7)
    assert step["swing_position"][-1] == pytest.approx(p["step_position"], abs=1e-7)
    # each plane's torque history integrates to its part of the cost
    assert simpson(np.square(step["torque"]), x=t) == pytest.approx(p["cost_x"], rel=2e-5)
    assert simpson(np.square(step["torque_y"]), x=t) == pytest.approx(p["cost_y"], rel=2e-5)
    assert step["cost"] == pytest.approx(p["cost"], rel=1e-9)
    curve = c["cost_curve"]
    k = curve["duration"].index(p["step_duration"])
    assert curve["cost_x"][k] + curve["cost_y"][k] == pytest.approx(p["cost"], rel=1e-7)
    for j, jx, jy in zip(curve["cost"], curve["cost_x"], curve["cost_y"], strict=True):
        assert (j is None) == (jx is None or jy is None)


def test_cost_curve_marks_the_step_width_rule():
    from lipsl.cli._api import parse_query
    from lipsl.cli._curves import curves

    pairs = [("v0", "0.3"), ("vy0", "-0.02"), ("min_step_width", "0.05")]
    c = curves(parse_query("predict", pairs))
    w = math.sqrt(9.81 / 0.9275)
    for t, j in zip(c["cost_curve"]["duration"], c["cost_curve"]["cost_y"], strict=True):
        y = -0.02 / w * math.exp(w * t)  # the lateral capture point at T
        assert (j is None) == (y > -0.05 * (1 - 1e-12)), t
    assert c["prediction"]["active_constraints"] == ["min_step_width"]
    # binding: the earliest duration at which xi_y(T) reaches -w, T_w = ln(w / |xi_y0|) / w0
    t_w = math.log(0.05 / (0.02 / w)) / w
    assert c["prediction"]["step_duration"] == pytest.approx(t_w, rel=1e-9)
    assert c["cost_curve"]["optimum"]["duration"] == c["prediction"]["step_duration"]


def test_multistep_histories_chain_the_plan(server):
    c = get_json(server, "/api/curves?v0=1.0&max_step_length=0.45&max_steps=2")[1]
    plan = c["prediction"]["steps"]
    assert len(c["steps"]) == len(plan) == 2
    assert c["cost_curve"]["optimum"] is None  # one step cannot capture here
    assert all(j is None for j in c["cost_curve"]["cost"])
    start = 0.0
    for got, want in zip(c["steps"], plan, strict=True):
        assert got["start"] == pytest.approx(start, abs=1e-12)
        assert got["landing"] == pytest.approx(want["step_position"], abs=1e-12)
        assert got["swing_position"][-1] == pytest.approx(want["step_position"], abs=1e-9)
        assert got["cost"] == pytest.approx(want["cost"], rel=1e-9)
        start += want["step_duration"]
    # the second swing starts at rest from the first stance foot; the pelvis is continuous
    second = c["steps"][1]
    assert second["swing_position"][0] == pytest.approx(0.0, abs=1e-12)
    assert second["swing_velocity"][0] == pytest.approx(0.0, abs=1e-12)
    first = c["steps"][0]
    assert second["pelvis_position"][0] == pytest.approx(first["pelvis_position"][-1])
    # the last step captures: the body's capture point is on the last foot at touchdown
    assert second["capture_point"][-1] == pytest.approx(plan[-1]["step_position"], abs=1e-9)


def test_curves_of_no_step_and_of_no_feasible_step(server):
    c = get_json(server, "/api/curves?v0=0")[1]
    assert c["steps"] == [] and c["prediction"]["step_needed"] is False
    c = get_json(server, "/api/curves?v0=2&max_step_length=0.5")[1]
    assert c["steps"] == [] and c["prediction"]["feasible"] is False
    assert all(j is None for j in c["cost_curve"]["cost"])
    assert all(j is not None and j > 0 for j in c["cost_curve"]["capture_cost"])
    assert get_json(server, "/api/curves?v0=x")[0] == 400


def test_cost_curve_marks_step_length_limit():
    from lipsl.cli._api import parse_query
    from lipsl.cli._curves import curves

    c = curves(parse_query("predict", [("v0", "1.2"), ("max_step_length", "0.9")]))
    w = math.sqrt(9.81 / 0.9275)
    for t, j in zip(c["cost_curve"]["duration"], c["cost_curve"]["cost"], strict=True):
        reach = 1.2 / w * math.exp(w * t)  # the capture point at T, from the stance foot
        assert (j is None) == (reach > 0.9 * (1 + 1e-12))


# -- the command: start, answer, Ctrl-C -------------------------------------------------


def test_ctrl_c_stops_the_server_cleanly():
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [sys.executable, "-m", "lipsl.cli", "explore", "--no-browser", "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    try:
        line = proc.stdout.readline()
        assert line.startswith("lipsl explore: serving on http://127.0.0.1:")
        port = int(line.split("127.0.0.1:")[1].split("/")[0])
        assert port > 0
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        conn.request("GET", "/api/predict?v0=0.4")
        resp = conn.getresponse()
        assert resp.status == 200 and json.loads(resp.read())["step_duration"] > 0
        conn.close()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0
    assert "Traceback" not in err and "Traceback" not in out
    assert err.strip() == "lipsl explore: stopped"


def test_port_in_use_is_one_line(capsys):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        err = cli_error(capsys, ["explore", "--no-browser", "--port", str(port)])
    assert err.startswith(f"lipsl: error: cannot listen on 127.0.0.1:{port}: ")
    assert cli_error(capsys, ["explore", "--port", "70000"]).startswith("lipsl: error: port")

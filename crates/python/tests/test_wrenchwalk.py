"""The Python package against the command line and against itself.

Every query answer must equal the ``wrenchwalk`` command line's JSON answer on the same input
(the same Rust code answers both: the numbers must agree to the bit, asserted to 1e-12), a
batched call must equal the same calls one at a time, bad input must raise ``ValueError``
with the command line's one-line message, a walk's arrays must equal its CSV, and
``walk_many`` must equal sequential walks.

Run by ``.ci/run`` in a fresh virtual environment after ``pip install ./crates/python``;
``WRENCHWALK_BIN`` names the command-line program built from the same checkout.
"""

import csv
import io
import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import wrenchwalk

ROOT = pathlib.Path(__file__).resolve().parents[3]
QUERIES = ROOT / "fixtures" / "queries"
ROBOT = ROOT / "fixtures" / "robots" / "paper_humanoid.urdf"


def cli(*args, stdin=None):
    """The command line's stdout, parsed as JSON when it is JSON."""
    binary = os.environ.get("WRENCHWALK_BIN")
    if not binary:
        pytest.fail("WRENCHWALK_BIN must name the wrenchwalk program (see .ci/run)")
    done = subprocess.run(
        [binary, *args], input=stdin, capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def close(a, b, path="answer"):
    """Asserts two JSON-like values are equal, numbers to 1e-12 relative."""
    if isinstance(a, dict):
        assert set(a) == set(b), f"{path}: keys {sorted(a)} vs {sorted(b)}"
        for k in a:
            close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, (list, tuple, np.ndarray)) and not isinstance(a, str):
        a, b = list(np.asarray(a).tolist()), list(np.asarray(b).tolist())
        assert len(a) == len(b), f"{path}: {len(a)} vs {len(b)} entries"
        for i, (x, y) in enumerate(zip(a, b)):
            close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert abs(a - b) <= 1e-12 * max(1.0, abs(a), abs(b)), f"{path}: {a} vs {b}"
    else:
        assert a == b, f"{path}: {a!r} vs {b!r}"


def contacts_of(query):
    c = query["contacts"]
    return wrenchwalk.Contacts(
        [x["position"] for x in c],
        [x["normal"] for x in c],
        [x["friction"] for x in c],
        reference=query.get("reference"),
    )


def double_support(mu=0.6):
    """Two soles, one tilted 15° and turned, the other higher: eight contacts."""
    corners = np.array([[0.12, 0.06], [-0.12, 0.06], [-0.12, -0.06], [0.12, -0.06]])
    tilt, yaw = math.radians(15), math.radians(20)
    rot = np.array(
        [
            [math.cos(yaw), -math.sin(yaw) * math.cos(tilt), math.sin(yaw) * math.sin(tilt)],
            [math.sin(yaw), math.cos(yaw) * math.cos(tilt), -math.cos(yaw) * math.sin(tilt)],
            [0, math.sin(tilt), math.cos(tilt)],
        ]
    )
    left = [rot @ [x, y, 0] + [0.1, 0.12, 0.03] for x, y in corners]
    right = [[x + 0.05, y - 0.12, 0.08] for x, y in corners]
    normals = [rot[:, 2]] * 4 + [[0, 0, 1.0]] * 4
    return {
        "contacts": [
            {"position": list(map(float, p)), "normal": list(map(float, n)), "friction": mu}
            for p, n in zip(left + right, normals)
        ],
        "reference": [0.05, 0.0, 0.8],
    }


def test_nearest_equals_the_command_line_on_the_fixture_and_a_tilted_double_support():
    single = json.loads((QUERIES / "single-support.json").read_text())
    tilted = double_support()
    tilted["point"] = [30.0, -20.0, 700.0, 15.0, -40.0, 5.0]
    outside = dict(tilted, point=[400.0, 0.0, 200.0, 0.0, 300.0, 0.0])
    for query in (single, tilted, outside):
        expected = json.loads(cli("cone", "nearest", stdin=json.dumps(query)))
        cone = wrenchwalk.WrenchCone(contacts_of(query), solver=query.get("solver", "auto"))
        got = cone.nearest(query["point"])
        close(
            {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in got.items()},
            expected,
        )
        assert cone.contains(query["point"]) == expected["inside"]


def test_ray_equals_the_command_line():
    query = json.loads((QUERIES / "single-support-ray.json").read_text())
    expected = json.loads(cli("cone", "ray", stdin=json.dumps(query)))
    cone = wrenchwalk.WrenchCone(contacts_of(query))
    got = cone.ray(query["origin"], query["direction"])
    if expected["empty"]:
        assert got is None
    else:
        high = expected["lambda_max"]
        close(list(got), [expected["lambda_min"], math.inf if high is None else high])


def test_static_domain_equals_the_command_line():
    query = double_support(mu=0.7)
    query.pop("reference")
    query["mass"] = 60.0
    query["directions"] = 32
    expected = json.loads(cli("domain", stdin=json.dumps(query)))
    got = wrenchwalk.static_domain(contacts_of(query), mass=60.0, directions=32)
    assert got["polygon"].shape == (len(expected["polygon"]), 2)
    close({k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in got.items()}, expected)


def test_batched_calls_equal_the_same_calls_one_at_a_time():
    rng = np.random.default_rng(7)
    query = double_support()
    cone = wrenchwalk.WrenchCone(contacts_of(query))
    w = rng.normal(size=(200, 6)) * [100, 100, 300, 50, 50, 20] + [0, 0, 700, 0, 0, 0]
    batch = cone.nearest(w)
    assert batch["forces"].shape == (200, 8, 3)
    inside = cone.contains(w)
    assert inside.dtype == np.bool_ and 0 < inside.sum() < 200
    for i in range(len(w)):
        one = cone.nearest(w[i])
        assert batch["distance"][i] == one["distance"]
        assert (batch["nearest"][i] == one["nearest"]).all()
        assert (batch["forces"][i] == one["forces"]).all()
        assert batch["inside"][i] == one["inside"] == inside[i] == cone.contains(w[i])
        assert batch["solver"][i] == one["solver"]
    direction = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    rays = cone.ray(w[:50], direction)
    assert rays.shape == (50, 2)
    for i in range(50):
        one = cone.ray(w[i], direction)
        if one is None:
            assert np.isnan(rays[i]).all()
        else:
            assert tuple(rays[i]) == one


def test_bad_input_raises_value_error_with_the_command_line_message():
    query = json.loads((QUERIES / "single-support.json").read_text())
    cone = wrenchwalk.WrenchCone(contacts_of(query))
    with pytest.raises(ValueError, match=r"^wrenchwalk: point: "):
        cone.nearest([0, 0, float("nan"), 0, 0, 0])
    with pytest.raises(ValueError, match=r"shape \(6,\) or \(n, 6\)"):
        cone.contains(np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r"^wrenchwalk: contacts\[1\]\.friction: "):
        wrenchwalk.Contacts(np.zeros((2, 3)), [[0, 0, 1], [0, 0, 1]], [0.5, -1.0]).__len__()
        wrenchwalk.WrenchCone(
            wrenchwalk.Contacts(np.zeros((2, 3)), [[0, 0, 1], [0, 0, 1]], [0.5, -1.0])
        )
    with pytest.raises(ValueError, match=r"^wrenchwalk: contacts\[0\]\.normal: "):
        wrenchwalk.WrenchCone(wrenchwalk.Contacts([[0, 0, 0]], [[0, 0, 0]], 0.5))
    with pytest.raises(ValueError, match=r"must have shape \(m, 3\)"):
        wrenchwalk.Contacts(np.zeros((2, 2)), np.zeros((2, 2)), 0.5)
    with pytest.raises(ValueError, match=r"solver: must be one of"):
        wrenchwalk.WrenchCone(contacts_of(query), solver="fast")
    with pytest.raises(ValueError, match=r"^wrenchwalk: direction: must be non-zero"):
        cone.ray(np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match="no-such-scenario"):
        wrenchwalk.walk("no-such-scenario")
    # The command line refuses the same point with the same message, but for the file name.
    bad = dict(query, point=[0, 0, 1e300, 0, 0, 0])
    done = subprocess.run(
        [os.environ["WRENCHWALK_BIN"], "cone", "nearest"],
        input=json.dumps(bad),
        capture_output=True,
        text=True,
    )
    assert done.returncode == 2
    with pytest.raises(ValueError) as python:
        cone.nearest(bad["point"])
    cli_message = done.stderr.strip().split(": ", 1)[1]
    assert str(python.value).split(": ", 1)[1] in cli_message


@pytest.fixture(scope="module")
def flat():
    return wrenchwalk.walk("flat")


def test_a_walk_is_the_command_line_s_walk_and_its_arrays_are_its_csv(flat, tmp_path):
    out = tmp_path / "walk"
    cli("walk", "flat", "--out", str(out))
    assert flat.csv() == (out / "pattern.csv").read_text()
    flat.to_csv(tmp_path / "p.csv")
    rows = list(csv.DictReader(io.StringIO((tmp_path / "p.csv").read_text())))
    assert len(rows) == len(flat) == len(flat.t)
    column = lambda name: np.array([float(r[name]) for r in rows])
    assert (column("t") == flat.t).all()
    for i, axis in enumerate("xyz"):
        assert (column(f"com_{axis}") == flat.com[:, i]).all()
        assert (column(f"com_v{axis}") == flat.com_velocity[:, i]).all()
        assert (column(f"com_a{axis}") == flat.com_acceleration[:, i]).all()
    for i, part in enumerate(["x", "y", "z", "qw", "qx", "qy", "qz"]):
        assert (column(f"pelvis_{part}") == flat.pelvis[:, i]).all()
        assert (column(f"left_sole_{part}") == flat.left_sole[:, i]).all()
    for j, name in enumerate(flat.joint_names):
        assert (column(name) == flat.joints[:, j]).all()
    assert [r["phase"] for r in rows] == flat.phase
    assert (column("left_foothold") == flat.footholds[:, 0]).all()
    summary = json.loads((out / "summary.json").read_text())
    close(flat.summary, dict(summary, scenario=flat.summary["scenario"]))


def test_walk_many_equals_walks_one_after_the_other(flat):
    names = ["flat", "slope-set-1", "flat", "cylinders-60deg"]
    many = wrenchwalk.walk_many(names, threads=2)
    assert [p.csv() for p in many] == [
        flat.csv() if n == "flat" else wrenchwalk.walk(n).csv() for n in names
    ]


def test_a_scenario_dict_walks_as_its_file(tmp_path):
    scenarios = ROOT / "fixtures" / "scenarios"
    fields = {
        "name": "flat ground",
        "terrain": str(scenarios / "../terrains/flat.toml"),
        "footsteps": str(scenarios / "../footsteps/flat.toml"),
        "robot": {
            "urdf": str(ROBOT),
            "root_link": "pelvis",
            "left_sole": "l_sole",
            "right_sole": "r_sole",
            "sole_length": 0.31,
            "sole_width": 0.14,
        },
    }
    import tomllib

    gait = tomllib.loads((scenarios / "flat.toml").read_text())["gait"]
    fields["gait"] = gait
    assert wrenchwalk.walk(fields).csv() == wrenchwalk.walk(str(scenarios / "flat.toml")).csv()
    with pytest.raises(ValueError, match="scenario"):
        wrenchwalk.walk(dict(fields, robot=dict(fields["robot"], urdf=object())))


def test_check_equals_the_command_line(flat, tmp_path):
    report = wrenchwalk.check(flat, "flat")
    assert report["passed"] is True
    flat.to_csv(tmp_path / "pattern.csv")
    out = tmp_path / "audit"
    cli("check", str(tmp_path / "pattern.csv"), "--scenario", "flat", "--out", str(out))
    close(report, json.loads((out / "audit.json").read_text()))
    with pytest.raises(TypeError, match="unexpected keyword"):
        wrenchwalk.check(flat, "flat", cone_tolerence=1e-6)
    with pytest.raises(ValueError, match="cone_tolerance"):
        wrenchwalk.check(flat, "flat", cone_tolerance=-1.0)


def test_replay_equals_the_command_line(flat, tmp_path):
    # A coarse physics step makes this replay short (the robot falls within seconds): the
    # point is the same report from the same code, not the walk.
    flat.to_csv(tmp_path / "pattern.csv")
    got = wrenchwalk.replay(tmp_path / "pattern.csv", "flat", ideal=True, time_step=0.01)
    out = tmp_path / "replay"
    binary = os.environ["WRENCHWALK_BIN"]
    subprocess.run(
        [binary, "replay", str(tmp_path / "pattern.csv"), "--scenario", "flat", "--ideal",
         "--time-step", "0.01", "--out", str(out)],
        capture_output=True,
        check=False,
    )
    close(got, json.loads((out / "replay.json").read_text()))
    with pytest.raises(ValueError, match="time_step"):
        wrenchwalk.replay(flat, "flat", time_step=-1.0)


def test_robot_kinematics_agree_with_the_walk(flat):
    robot = wrenchwalk.Robot.from_urdf(ROBOT)
    assert robot.dof_names == flat.joint_names
    pose = wrenchwalk.pose_matrix
    for k in (0, len(flat) // 2, len(flat) - 1):
        q, pelvis = flat.joints[k], pose(flat.pelvis[k])
        # The generator tracks the whole-body CoM: the planned CoM is the posture's CoM.
        assert np.abs(robot.com(q, pelvis) - flat.com[k]).max() < 1e-4
        sole = robot.fk(q, "l_sole", pelvis)
        assert np.abs(sole - pose(flat.left_sole[k])).max() < 1e-6
        # Leg IK from a perturbed seed brings the sole back to the same pose.
        seed = q + 0.02
        solved, report = robot.leg_ik("left", sole, seed, pelvis)
        assert report["position_error"] < 1e-9
        assert np.abs(robot.fk(solved, "l_sole", pelvis) - sole).max() < 1e-8
    with pytest.raises(ValueError, match="configuration"):
        robot.com(np.zeros(3))
    with pytest.raises(ValueError, match="rigid transform"):
        robot.com(robot.zero_configuration(), np.ones((4, 4)))


def _matrix(p):
    """A pattern pose `x, y, z, qw, qx, qy, qz` as a 4×4 matrix."""
    x, y, z, w, i, j, k = p
    n = math.sqrt(w * w + i * i + j * j + k * k)
    w, i, j, k = w / n, i / n, j / n, k / n
    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (j * j + k * k), 2 * (i * j - k * w), 2 * (i * k + j * w)],
        [2 * (i * j + k * w), 1 - 2 * (i * i + k * k), 2 * (j * k - i * w)],
        [2 * (i * k - j * w), 2 * (j * k + i * w), 1 - 2 * (i * i + j * j)],
    ]
    m[:3, 3] = [x, y, z]
    return m


def test_pose_matrix_is_the_quaternions_rotation_batched_as_looped(flat):
    rng = np.random.default_rng(3)
    q = rng.normal(size=(50, 4))
    rows = np.hstack([rng.normal(size=(50, 3)), q / np.linalg.norm(q, axis=1, keepdims=True)])
    rows = np.vstack([rows, flat.pelvis[::500], flat.left_sole[::500]])
    batched = wrenchwalk.pose_matrix(rows)
    assert batched.shape == (len(rows), 4, 4)
    for row, m in zip(rows, batched):
        assert np.abs(m - _matrix(row)).max() < 1e-12
        assert np.array_equal(m, wrenchwalk.pose_matrix(row))
    # A yaw of 90°: x goes to y.
    yaw = wrenchwalk.pose_matrix([1, 2, 3, math.sqrt(0.5), 0, 0, math.sqrt(0.5)])
    assert np.allclose(yaw @ [1, 0, 0, 1], [1, 3, 3, 1])
    with pytest.raises(ValueError, match="unit norm"):
        wrenchwalk.pose_matrix([0, 0, 0, 2, 0, 0, 0])
    with pytest.raises(ValueError, match=r"shape \(7,\) or \(n, 7\)"):
        wrenchwalk.pose_matrix(np.zeros((2, 6)))
    with pytest.raises(ValueError, match="finite"):
        wrenchwalk.pose_matrix([0, 0, math.nan, 1, 0, 0, 0])


def test_the_readme_example_runs_as_it_stands(tmp_path):
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## From Python", 1)[1]
    block = section.split("```python\n", 1)[1].split("```", 1)[0]
    done = subprocess.run(
        [os.sys.executable, "-c", block], cwd=tmp_path, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert "Pattern(" in done.stdout
    assert (tmp_path / "pattern.csv").is_file()


def test_docs_python_md_documents_every_public_name():
    """The API section of docs/python.md names every export and every public attribute."""
    page = (ROOT / "docs" / "python.md").read_text()
    api = page.split("## The API", 1)[1].split("## A walkthrough", 1)[0]
    missing = [n for n in wrenchwalk.__all__ if n != "__version__" and f"{n}" not in api]
    for cls in (wrenchwalk.Contacts, wrenchwalk.WrenchCone, wrenchwalk.Robot, wrenchwalk.Pattern):
        missing += [
            f"{cls.__name__}.{n}" for n in dir(cls) if not n.startswith("_") and f"`{n}" not in api
            and f".{n}(" not in api and f".{n}`" not in api
        ]
    assert not missing, f"docs/python.md does not document {missing}"


def test_the_ray_example_gathers_the_patterns_walk_many_makes(tmp_path):
    import ray  # noqa: F401  (CI installs Ray from PyPI into the test environment)

    names = ["flat", "slope-set-1", "slope-set-2", "cylinders-60deg"]
    out = tmp_path / "walks.npz"
    done = subprocess.run(
        [os.sys.executable, str(ROOT / "examples" / "python" / "ray_batch.py"),
         "--workers", "2", "--out", str(out), *names],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    archive = np.load(out)
    for name, pattern in zip(names, wrenchwalk.walk_many(names)):
        for column in ("t", "com", "pelvis", "joints", "footholds"):
            assert (archive[f"{name}/{column}"] == getattr(pattern, column)).all(), column
        assert list(archive[f"{name}/phase"]) == pattern.phase
        assert list(archive[f"{name}/joint_names"]) == pattern.joint_names

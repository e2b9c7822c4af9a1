"""The MuJoCo scene of `wrenchwalk export mjcf`, played exactly as its README says, walks.

For the built-in walks `flat` and `slope-set-1`: the release binary runs `walk` and
`export mjcf`, the Python block of the exported README.md is executed as it stands (in a
namespace, from the export directory), and the pelvis it recorded after every time step is
compared with the pattern's:

- the robot does not fall: its pelvis height within FALL_HEIGHT of the plan's at every step
  and of the plan's final pelvis height at the end, and its tilt below FALL_TILT_DEG at every
  step and at the end;
- it walks the pattern: the pelvis within TRACK of the plan's, per axis, at every step.

Run it with the binary's path in WRENCHWALK_BIN (CI's stage does, in its venv):

    cargo build --release -p wrenchwalk
    WRENCHWALK_BIN=target/release/wrenchwalk python -m pytest crates/wrenchwalk/tests/mujoco

Needs the PyPI packages `mujoco numpy pytest` (.ci/run pins the versions it was tested with).
"""

import contextlib
import io
import math
import os
import re
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

SCENARIOS = ["flat", "slope-set-1"]

# A fallen robot's pelvis is tens of centimetres lower and tilted by tens of degrees; these
# bands are far outside what a standing walk does (millimetres, under a degree) and far
# inside a fall.
FALL_HEIGHT = 0.05  # m
FALL_TILT_DEG = 10.0
# Walking the pattern: the pelvis within 2 cm of the plan per axis, the bound the replay's
# CoM is held to (issue #15).
TRACK = 0.02  # m


def binary():
    path = os.environ.get("WRENCHWALK_BIN")
    if not path:
        pytest.fail(
            "WRENCHWALK_BIN is not set: build `cargo build --release -p wrenchwalk` and set "
            "WRENCHWALK_BIN=target/release/wrenchwalk"
        )
    if not Path(path).is_file():
        pytest.fail(f"WRENCHWALK_BIN={path} is not a file")
    return str(Path(path).resolve())


def readme_code(readme):
    """The README's one ```python block, as it stands."""
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert len(blocks) == 1, f"the README has {len(blocks)} python blocks, not one"
    return blocks[0]


def tilt_deg(quaternions):
    """Angle between the pelvis's z axis and the world's, degrees, per row (w x y z)."""
    w, x, y, z = (quaternions[:, i] for i in range(4))
    norm = np.sum(quaternions**2, axis=1)
    # The world z component of the rotated z axis: 1 - 2(x² + y²) for a unit quaternion.
    up_z = 1.0 - 2.0 * (x**2 + y**2) / norm
    return np.degrees(np.arccos(np.clip(up_z, -1.0, 1.0)))


@pytest.fixture(scope="module", params=SCENARIOS)
def played(request, tmp_path_factory):
    """One scenario walked, exported and played by the README's code: its namespace."""
    scenario = request.param
    work = tmp_path_factory.mktemp(scenario)
    exe = binary()
    subprocess.run([exe, "walk", scenario, "--out", str(work / "walk")], check=True,
                   capture_output=True)
    scene = work / "mjcf"
    subprocess.run([exe, "export", "mjcf", str(work / "walk" / "pattern.csv"), "--scenario",
                    scenario, "--out", str(scene)], check=True, capture_output=True)
    code = readme_code((scene / "README.md").read_text())
    namespace = {"__name__": "readme"}
    printed = io.StringIO()
    here = os.getcwd()
    os.chdir(scene)
    try:
        start = time.perf_counter()
        with contextlib.redirect_stdout(printed):
            exec(compile(code, str(scene / "README.md"), "exec"), namespace)
        namespace["wall"] = time.perf_counter() - start
    finally:
        os.chdir(here)
    namespace["printed"] = printed.getvalue()
    namespace["scenario"] = scenario
    return namespace


def recorded(ns):
    """The pelvis poses the README's loop recorded, and the plan's positions at those times."""
    for name in ("base", "planned"):
        if name not in ns:
            pytest.fail(
                f"the README's snippet does not record `{name}` (the pelvis after every step "
                "and the pattern's pelvis at the same times)"
            )
    base, planned = ns["base"], ns["planned"]
    assert len(base) == len(planned) > 0
    return base, planned


def test_the_robot_does_not_fall(played):
    ns = played
    model, data = ns["model"], ns["data"]
    rows = ns["rows"]
    final_height = rows[-1, 3 + model.nu]  # the pattern's last pelvis_z
    # At the end: the snippet's own model and data.
    end_tilt = tilt_deg(np.array([data.qpos[3:7]]))[0]
    assert abs(data.qpos[2] - final_height) < FALL_HEIGHT, (
        f"{ns['scenario']}: the pelvis ends at z = {data.qpos[2]:.3f} m, the plan at "
        f"{final_height:.3f} m"
    )
    assert end_tilt < FALL_TILT_DEG, f"{ns['scenario']}: the pelvis ends tilted {end_tilt:.1f}°"
    # Throughout.
    base, planned = recorded(ns)
    dz = np.abs(base[:, 2] - planned[:, 2])
    tilt = tilt_deg(base[:, 3:7])
    dt = model.opt.timestep
    first_low = np.argmax(dz >= FALL_HEIGHT)
    assert dz.max() < FALL_HEIGHT, (
        f"{ns['scenario']}: the pelvis is {dz.max():.3f} m off the plan's height; first "
        f"{FALL_HEIGHT} m off at t = {ns['steps'][first_low] + dt:.2f} s"
    )
    first_tilted = np.argmax(tilt >= FALL_TILT_DEG)
    assert tilt.max() < FALL_TILT_DEG, (
        f"{ns['scenario']}: the pelvis tilts {tilt.max():.1f}°; first {FALL_TILT_DEG}° at "
        f"t = {ns['steps'][first_tilted] + dt:.2f} s"
    )


def test_the_robot_walks_the_pattern(played):
    ns = played
    base, planned = recorded(ns)
    deviation = np.abs(base[:, :3] - planned)
    worst = deviation.max(axis=0)
    end = base[-1, :3] - planned[-1]
    # What docs/validation.md reports (pytest -s shows it).
    print(
        f"\n{ns['scenario']}: {len(base)} steps of {ns['model'].opt.timestep} s in "
        f"{ns['wall']:.1f} s; pelvis − plan largest |x y z| {np.round(worst * 1e3, 1)} mm, at "
        f"the end {np.round(end * 1e3, 1)} mm; largest tilt {tilt_deg(base[:, 3:7]).max():.2f}°"
    )
    assert (worst < TRACK).all(), (
        f"{ns['scenario']}: the pelvis strays {np.round(worst * 1e3, 1)} mm (x y z) from the "
        f"plan, more than {TRACK * 1e3:.0f} mm"
    )


def test_the_snippet_prints_what_it_measured(played):
    # The README promises the end pose and the largest deviation; the code is what printed it.
    printed = played["printed"]
    assert "pelvis at" in printed and "largest |x y z|" in printed, printed
    assert math.isfinite(played["wall"])

"""A walk through the `wrenchwalk` Python package: cones, support regions, a walk, its audit.

A plain Python file in the percent format (``# %%`` cells, read by VS Code, Jupytext and
Spyder as a notebook). ``cargo xtask docs`` runs it cell by cell and writes the result, code,
printed output and figures, into ``docs/python.md``; run it yourself from the repository's
root with the package and matplotlib installed:

    pip install ./crates/python matplotlib
    python examples/python/walkthrough.py          # figures into ./figures

``WRENCHWALK_FIGURES`` names another directory for the figures.
"""

# %% [markdown]
# ## Setting up
#
# Everything below uses numpy arrays in and out; wrenches are `[f; m]` (N, N·m) with moments
# about the world origin unless a contact set names another reference. Figures are written by
# `save`, deterministically (no date, fixed ids), so that the page only changes when a number
# does.

# %%
import os
from pathlib import Path

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt
import numpy as np

import wrenchwalk

matplotlib.rcParams.update({"svg.hashsalt": "wrenchwalk", "svg.fonttype": "none", "font.size": 9})
FIGURES = Path(os.environ.get("WRENCHWALK_FIGURES", "figures"))
np.set_printoptions(precision=4, suppress=True)


def save(fig, name):
    """Writes `fig` as FIGURES/name (an SVG without a date) and closes it."""
    FIGURES.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURES / name, metadata={"Date": None}, bbox_inches="tight")
    plt.close(fig)


print("wrenchwalk", wrenchwalk.__version__, "· built-in scenarios:", ", ".join(wrenchwalk.BUILT_IN))

# %% [markdown]
# ## A contact wrench cone
#
# Two feet of the paper's robot (soles 0.31 × 0.14 m, four corner contacts each, μ = 0.5): the
# left one on flat ground, the right one half a step ahead on a 15° slope, 5 cm up. The feet
# are not coplanar, so the support region is not the convex hull of the corners and the
# usual ZMP test does not apply; the cone is exact (second-order friction cones, no pyramid).

# %%
MASS = 75.0
G = 9.81


def sole(center, pitch):
    """The four corners and the normal of a 0.31 × 0.14 m sole pitched about y."""
    c, s = np.cos(pitch), np.sin(pitch)
    rotation = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    corners = np.array([[0.155, 0.07, 0], [-0.155, 0.07, 0], [-0.155, -0.07, 0], [0.155, -0.07, 0]])
    return center + corners @ rotation.T, np.tile(rotation[:, 2], (4, 1))


left, left_n = sole(np.array([0.0, 0.1, 0.0]), 0.0)
right, right_n = sole(np.array([0.25, -0.1, 0.05]), np.radians(-15))
contacts = wrenchwalk.Contacts(np.vstack([left, right]), np.vstack([left_n, right_n]), friction=0.5)
cone = wrenchwalk.WrenchCone(contacts)
print(len(contacts), "contacts, normals of the right sole:", contacts.normals[4])


def standing(com):
    """−w_G for the CoM at `com` (n, 3): the wrench the contacts must supply to stand still."""
    com = np.atleast_2d(com)
    f = np.tile([0.0, 0.0, MASS * G], (len(com), 1))
    return np.hstack([f, np.cross(com, f)])


between = standing([0.12, 0.0, 0.8])[0]
answer = cone.nearest(between)
print("inside:", answer["inside"], "· distance:", answer["distance"], "· solver:", answer["solver"])
print("contact forces (N), one row per corner:")
print(answer["forces"])

# %% [markdown]
# `nearest` answers with the contact forces that make up the nearest wrench of the cone: here
# the demand itself, so the forces are a certificate that the robot can stand there (each row
# inside its friction cone, their wrench equal to the demand to round-off). Outside, the
# distance is the size of the smallest change of demand that would make it feasible.

# %%
forces = answer["forces"]
lever = contacts.positions
supplied = np.concatenate([forces.sum(axis=0), np.cross(lever, forces).sum(axis=0)])
print("|supplied − demand| =", np.abs(supplied - between).max())
tangential = forces - (forces * contacts.normals).sum(axis=1, keepdims=True) * contacts.normals
print("largest |f_t| / (μ f_n):", (np.linalg.norm(tangential, axis=1) / (0.5 * (forces * contacts.normals).sum(axis=1) + 1e-300)).max())

outside = standing([0.12, 0.35, 0.8])[0]
far = cone.nearest(outside)
print("CoM over y = 0.35 m: inside", far["inside"], "· distance", round(far["distance"], 3))

# %% [markdown]
# ## The static support region, two ways
#
# `contains` over a batch of wrenches runs in Rust with the GIL released: 6561 standing
# demands on a grid of CoM positions take milliseconds. The region it marks must agree with
# `static_domain`, which finds the same region's boundary by ray intervals (64 directions) —
# two independent computations of one set.

# %%
xs, ys = np.meshgrid(np.linspace(-0.3, 0.55, 81), np.linspace(-0.35, 0.35, 81))
grid = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 0.8)])
inside = cone.contains(standing(grid))
domain = wrenchwalk.static_domain(contacts, mass=MASS, directions=64)
print(inside.sum(), "of", len(grid), "grid points inside · domain:", len(domain["polygon"]), "vertices, clipped:", domain["clipped"])

fig, ax = plt.subplots(figsize=(5.5, 4.2))
mask = inside.reshape(xs.shape).astype(float)
ax.contourf(xs, ys, mask, levels=[0.5, 1.5], colors=["#b8e0b0"])
ax.contour(xs, ys, mask, levels=[0.5], colors=["tab:green"], linewidths=0.8)
ax.plot([], [], color="tab:green", lw=4, alpha=0.5, label="contains, on the grid")
polygon = np.vstack([domain["polygon"], domain["polygon"][:1]])
ax.plot(polygon[:, 0], polygon[:, 1], color="black", lw=1.2, label="static_domain")
for corners, name in ((left, "left sole (flat)"), (right, "right sole (15°)")):
    loop = np.vstack([corners, corners[:1]])
    ax.plot(loop[:, 0], loop[:, 1], "--", lw=1, label=name)
ax.set(xlabel="CoM x (m)", ylabel="CoM y (m)", aspect="equal", title="Where the robot can stand still")
ax.legend(loc="upper left", fontsize=7)
save(fig, "python-static-region.svg")

# %% [markdown]
# ![The static support region of the two feet: the grid points `contains` accepts, inside the
# polygon `static_domain` finds](figures/python-static-region.svg)
#
# A ray interval answers "how far can the demand go along a direction": from the standing
# demand, by how much can the robot accelerate its CoM forward (the extra force `M a` at the
# CoM, with its moment) before no contact forces can supply it?

# %%
com = np.array([0.12, 0.0, 0.8])
push = np.concatenate([[MASS, 0.0, 0.0], np.cross(com, [MASS, 0.0, 0.0])])  # per m/s² forward
low, high = cone.ray(between, push)
print(f"forward acceleration from {low:.3f} to {high:.3f} m/s² keeps the demand in the cone")
print("a batch of rays gives one row each:", cone.ray(np.vstack([between, outside]), np.vstack([push, push])).round(3).tolist())

# %% [markdown]
# ## A walk
#
# `walk` takes a built-in's name, a scenario file's path, or the scenario as a dict (the TOML
# file's tables). The pattern's columns are numpy arrays, one row per 5 ms sample.

# %%
pattern = wrenchwalk.walk("slope-set-1")
print(pattern)
print("columns:", pattern.com.shape, pattern.left_sole.shape, pattern.joints.shape, "·", len(pattern.joint_names), "joints")
print("phases:", sorted(set(pattern.phase)), "· footholds of sample 2000:", pattern.footholds[2000])
print("CoM heights chosen per step (m):", [round(row["height_m"], 3) for row in pattern.summary["com_heights"]])

fig, axes = plt.subplots(3, 1, figsize=(7, 5.4), sharex=True)
for axis, ax in enumerate(axes):
    ax.plot(pattern.t, pattern.left_sole[:, axis], label="left sole")
    ax.plot(pattern.t, pattern.right_sole[:, axis], label="right sole")
    ax.plot(pattern.t, pattern.com[:, axis], color="black", label="CoM")
    ax.set(ylabel=f"{'xyz'[axis]} (m)")
axes[0].set_title("Slope set 1: the CoM and the soles")
axes[0].legend(fontsize=7, ncols=3)
axes[-1].set_xlabel("t (s)")
save(fig, "python-walk.svg")

# %% [markdown]
# ![Slope set 1: the CoM and the soles along x, y and z over time](figures/python-walk.svg)
#
# The joint columns are named; here the left leg's pitch joints over the first steps.

# %%
names = pattern.joint_names
legs = [n for n in names if n.startswith("l_") and n.split("_")[1] in ("hip", "knee", "ankle") and n.endswith("pitch")]
fig, ax = plt.subplots(figsize=(7, 2.8))
first = pattern.t < 12
for n in legs:
    ax.plot(pattern.t[first], np.degrees(pattern.joints[first, names.index(n)]), label=n)
ax.set(xlabel="t (s)", ylabel="angle (°)", title="Left leg, pitch joints")
ax.legend(fontsize=7, ncols=len(legs))
save(fig, "python-joints.svg")
print(legs)

# %% [markdown]
# ![The left leg's pitch joints over the first twelve seconds](figures/python-joints.svg)
#
# ## The audit
#
# `check` is the command line's independent auditor: it recomputes every sample's demand from
# the pattern alone, decides it against the exact cone, and reports joint torques against the
# URDF's effort limits, jerk and touch-down speeds. The report is `audit.json`'s as a dict.

# %%
audit = wrenchwalk.check(pattern, "slope-set-1")
print("passed:", audit["passed"], "·", audit["samples"], "samples · failures:", audit["failures"])
print({phase: round(v["min_margin"], 2) for phase, v in audit["phases"].items()}, "smallest margins (N or N·m)")
print("jerk max", round(audit["jerk"]["max"], 3), "of", audit["jerk"]["bound"], "m/s³ · touch-down speed max", round(audit["landing"]["max_touchdown_speed"], 4), "m/s")
worst = sorted(audit["torques"]["joints"], key=lambda j: -j["ratio"])[:4]
for j in worst:
    print(f"  {j['joint']:<16} peak {j['peak']:7.2f} N·m of {j['effort_limit']:5.0f} at t = {j['t']:.3f} s")

# %% [markdown]
# ## The robot
#
# `Robot.from_urdf` reads a URDF as published (no edits): the kinematic tree, masses, limits.
# The pattern's joints and pelvis pose give back its CoM, which is the pattern's CoM column;
# `pose_matrix` turns the pattern's seven pose columns into the 4 × 4 matrices `Robot` takes.

# %%
robot = wrenchwalk.Robot.from_urdf("fixtures/robots/paper_humanoid.urdf")
print(robot.name, robot.mass, "kg,", len(robot.dof_names), "joints")
q = np.array([pattern.joints[2000, names.index(n)] for n in robot.dof_names])
print("CoM from the URDF:", robot.com(q, wrenchwalk.pose_matrix(pattern.pelvis[2000])), "· in the pattern:", pattern.com[2000])

# %% [markdown]
# ## Many scenarios at once
#
# `walk_many` generates on a rayon pool with the GIL released; `examples/python/ray_batch.py`
# does the same over a Ray cluster. `replay` plays a pattern on the physics simulator; the ideal
# robot with a coarse step is quick, the robot as built (URDF effort limits, servos, soft
# contact, the stabiliser) takes about a minute per walk.

# %%
patterns = wrenchwalk.walk_many(wrenchwalk.BUILT_IN, threads=2)
for name, p in zip(wrenchwalk.BUILT_IN, patterns):
    print(f"{name:<16} {p.steps:2d} steps, {p.duration:6.2f} s, {len(p)} samples")
report = wrenchwalk.replay(patterns[0], wrenchwalk.BUILT_IN[0], ideal=True, time_step=0.01)
print("replayed", report["simulated_time"], "s, fell:", report["fell"])

"""Walking patterns for many scenarios over a Ray cluster, gathered into one .npz file.

For users who outgrow one machine: `wrenchwalk.walk_many` generates in parallel on the cores
of one process; this runs one Ray task per scenario on every node of a cluster (or on a local
Ray instance), then gathers the patterns' columns into one numpy archive, keyed
``<scenario>/<column>`` (``t``, ``com``, ``com_velocity``, ``com_acceleration``, ``pelvis``,
``left_sole``, ``right_sole``, ``joints``, ``footholds``, ``phase``, ``joint_names``).

    python examples/python/ray_batch.py --workers 2 --out walks.npz flat slope-set-1
    python examples/python/ray_batch.py --address auto --out walks.npz my/scenarios/*.toml

Each scenario is a built-in's name or a scenario file's path (readable on every node). Needs
the `wrenchwalk` package (``pip install ./crates/python``) and ``ray`` on every node.
"""

import argparse

import numpy as np
import ray

import wrenchwalk

COLUMNS = (
    "t",
    "com",
    "com_velocity",
    "com_acceleration",
    "pelvis",
    "left_sole",
    "right_sole",
    "joints",
    "footholds",
)


@ray.remote
def walk_one(scenario):
    """One scenario's pattern as plain arrays (what crosses the cluster)."""
    pattern = wrenchwalk.walk(scenario)
    columns = {name: getattr(pattern, name) for name in COLUMNS}
    columns["phase"] = np.array(pattern.phase)
    columns["joint_names"] = np.array(pattern.joint_names)
    return scenario, columns


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenarios", nargs="*", help="built-in names or scenario files (default: every built-in)")
    parser.add_argument("--out", default="walks.npz", help="the archive to write (default walks.npz)")
    parser.add_argument("--address", default=None, help="a Ray cluster's address (default: start a local Ray instance)")
    parser.add_argument("--workers", type=int, default=None, help="CPUs of the local Ray instance (default: all)")
    args = parser.parse_args(argv)
    scenarios = args.scenarios or list(wrenchwalk.BUILT_IN)
    if args.address:
        ray.init(address=args.address)
    else:
        ray.init(num_cpus=args.workers, include_dashboard=False)
    try:
        results = ray.get([walk_one.remote(s) for s in scenarios])
    finally:
        ray.shutdown()
    archive = {}
    for scenario, columns in results:
        for name, values in columns.items():
            archive[f"{scenario}/{name}"] = values
    np.savez(args.out, **archive)
    for scenario, columns in results:
        print(f"{scenario}: {len(columns['t'])} samples, {columns['t'][-1]:.2f} s")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

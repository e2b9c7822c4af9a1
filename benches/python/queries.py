"""The cone queries from Python: batched and one call per query, against the Rust bench.

Run by ``cargo xtask bench`` (with ``WRENCHWALK_PYTHON`` naming a Python that has the
``wrenchwalk`` package) after ``benches/queries.rs``, which writes the cone and the demands it
timed into ``queries.json`` with the Rust loop's cost per query:

    python benches/python/queries.py target/wrenchwalk-bench/queries.json out.json

For ``contains`` and ``nearest`` it times one ``(n, 6)`` call (the loop in Rust, the GIL
released) and ``n`` calls of one ``(6,)`` wrench each from a Python loop, the two in turn in
every repeat; it reports the medians per query (as the Rust bench times its loop) and the
median of the per-repeat difference, the cost of a call from Python. Every answer must equal
the Rust bench's, or this fails.
"""

import json
import platform
import statistics
import sys
import time

import numpy as np

import wrenchwalk

#: Repeats of the whole set of queries (medians are reported).
REPEATS = {"contains": 41, "nearest": 15}


def timed(call):
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def costs(batched, single, queries, repeats):
    """Medians per query, µs, of `batched()`, of `single()`, and of their difference, the two
    timed in turn in each repeat so that the machine's load moves both alike."""
    b, s, d = [], [], []
    for _ in range(repeats):
        tb, ts = timed(batched), timed(single)
        b.append(tb)
        s.append(ts)
        d.append(ts - tb)
    return {
        name: statistics.median(v) / queries * 1e6
        for name, v in (("batched_us", b), ("single_us", s), ("per_call_us", d))
    }


def main(case_path, out_path):
    case = json.load(open(case_path, encoding="utf-8"))
    cone = wrenchwalk.WrenchCone(
        wrenchwalk.Contacts(case["positions"], case["normals"], np.array(case["friction"]))
    )
    batch = np.array(case["wrenches"], dtype=float)
    rows = list(batch)
    n = len(batch)
    expected = np.array(case["inside"])
    if not np.array_equal(cone.contains(batch), expected):
        raise SystemExit("batched contains differs from the Rust bench's answers")
    if [cone.contains(w) for w in rows] != expected.tolist():
        raise SystemExit("contains one at a time differs from the Rust bench's answers")
    if not np.array_equal(cone.nearest(batch)["inside"], expected):
        raise SystemExit("batched nearest's `inside` differs from the Rust bench's contains")
    result = {
        "queries": n,
        "contacts": len(case["positions"]),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "wrenchwalk": wrenchwalk.__version__,
        "rust_us": case["rust_us"],
    }
    for name in ("contains", "nearest"):
        query = getattr(cone, name)
        result[name] = costs(
            lambda: query(batch), lambda: [query(w) for w in rows], n, REPEATS[name]
        )
    json.dump(result, open(out_path, "w", encoding="utf-8"), indent=1)
    for name in ("contains", "nearest"):
        r = result[name]
        print(
            f"{name}: Rust {result['rust_us'][name]:.2f} µs per query; Python batched "
            f"{r['batched_us']:.2f} µs, one per call {r['single_us']:.2f} µs, "
            f"{r['per_call_us']:.2f} µs more per call"
        )


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    main(sys.argv[1], sys.argv[2])

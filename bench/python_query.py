#!/usr/bin/python3
"""Map.values and Map.is_free throughput against the C++ reader on the same file.

    PYTHONPATH=build/release/python bench/python_query.py MAP.cspz [--tool build/release/tools/cspz/cspz]

Draws 1,000,000 configurations uniform over the grid (--queries), times Map.values (nearest) and
Map.is_free on them, each after one untimed pass of the same array (the reader's cache warmed as
`cspz bench query` warms it), and runs `cspz bench query MAP --json` for the C++ reader's
random_queries_per_s: value plus is_free per configuration, uniform over the grid, after one
untimed pass. Prints one JSON object, the figures by wall time and by process CPU time;
python_vs_cpp is the module's value-plus-is_free rate over the C++ reader's (issue 16's target:
at least 0.5).
"""
import argparse
import json
import subprocess
import time

import numpy as np

import cspz


def per_second(fn, angles):
    """Calls per second of fn on the rows of angles: wall time, and process CPU time."""
    fn(angles)  # untimed: loads the blocks the queries touch
    wall, cpu = time.perf_counter(), time.process_time()
    fn(angles)
    return {"wall": len(angles) / (time.perf_counter() - wall), "cpu": len(angles) / (time.process_time() - cpu)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("map")
    parser.add_argument("--tool", default="cspz")
    parser.add_argument("--queries", type=int, default=1_000_000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    m = cspz.open(args.map)
    lo = np.array([a[0] for a in m.axes])
    hi = np.array([a[1] for a in m.axes])
    angles = lo + np.random.default_rng(args.seed).random((args.queries, m.rank)) * (hi - lo)
    values = per_second(m.values, angles)
    is_free = per_second(m.is_free, angles)
    cpp = json.loads(subprocess.run([args.tool, "bench", "query", args.map, "--json", "--queries", str(args.queries)],
                                    check=True, capture_output=True, text=True).stdout)
    out = {"file": args.map, "queries": args.queries, "cpp_random_queries": cpp["random_queries"]}
    for clock, cpp_figures in (("wall", cpp), ("cpu", cpp["cpu"])):
        both = 1.0 / (1.0 / values[clock] + 1.0 / is_free[clock])
        out[clock] = {"values_per_s": values[clock], "is_free_per_s": is_free[clock],
                      "values_and_is_free_per_s": both,
                      "cpp_random_queries_per_s": cpp_figures["random_queries_per_s"],
                      "python_vs_cpp": both / cpp_figures["random_queries_per_s"]}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()

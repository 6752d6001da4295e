#!/usr/bin/env python3
"""A lab run or a sweep on Ray: one Ray task per shard, then `dynpush merge` of their parts.

    python deploy/ray/lab.py [--address ADDR] eval OUT N EVAL_ARGS...
    python deploy/ray/lab.py [--address ADDR] sweep SWEEP.toml OUT [--plot FILE.svg]

Each task runs `dynpush eval EVAL_ARGS... --shard I/N --out OUT` (or `dynpush sweep SWEEP.toml
--out OUT --task K`) on a worker, one CPU each; a task whose worker dies is retried and resumes
its own part file. OUT must be a directory every worker sees (a shared file system). When every
task has ended, the parts are merged here into OUT/report.json and OUT/report.txt.

Without --address this starts a Ray instance of its own on 127.0.0.1 (no dashboard) and stops it
at the end; --address auto joins a running cluster. DYNPUSH_BIN names the binary the workers run
(default: dynpush on the PATH).
"""

import argparse
import os
import subprocess
import sys
import time

import ray


@ray.remote(num_cpus=1, max_retries=3, retry_exceptions=False)
def run_task(argv, cwd):
    """One shard: the dynpush command, its exit code and its last lines of stderr."""
    p = subprocess.run(argv, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stderr[-2000:]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--address", help="a running Ray cluster (auto: the local one); default: start one")
    ap.add_argument("mode", choices=["eval", "sweep"])
    ap.add_argument("rest", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    binary = os.path.abspath(os.environ["DYNPUSH_BIN"]) if os.environ.get("DYNPUSH_BIN") else "dynpush"
    cwd = os.getcwd()
    plot = None
    if a.mode == "eval":
        if len(a.rest) < 3:
            ap.error("eval OUT N EVAL_ARGS...")
        out, n, eval_args = os.path.abspath(a.rest[0]), int(a.rest[1]), a.rest[2:]
        if n < 1:
            ap.error("N must be at least 1")
        tasks = [[binary, "eval", *eval_args, "--json", "--threads", "1", "--shard", f"{i}/{n}", "--out", out]
                 for i in range(n)]
    else:
        if len(a.rest) < 2:
            ap.error("sweep SWEEP.toml OUT [--plot FILE.svg]")
        sweep, out = os.path.abspath(a.rest[0]), os.path.abspath(a.rest[1])
        if a.rest[2:4] and a.rest[2] == "--plot" and len(a.rest) > 3:
            plot = os.path.abspath(a.rest[3])
        n = int(subprocess.run([binary, "sweep", sweep, "--tasks"], check=True, capture_output=True,
                               text=True).stdout)
        tasks = [[binary, "sweep", sweep, "--out", out, "--task", str(k), "--json", "--threads", "1"]
                 for k in range(n)]
    os.makedirs(out, exist_ok=True)

    if a.address:
        ray.init(address=a.address, log_to_driver=False)
    else:
        # A private instance on loopback: nothing listens beyond 127.0.0.1.
        ray.init(_node_ip_address="127.0.0.1", include_dashboard=False, log_to_driver=False,
                 configure_logging=False)
    started = time.monotonic()
    try:
        refs = [run_task.remote(t, cwd) for t in tasks]
        failed = []
        for k, ref in enumerate(refs):
            code, err = ray.get(ref)
            if code != 0:
                failed.append((k, code, err.strip().splitlines()[-1:] or [""]))
        print(f"ray: {len(tasks)} tasks in {time.monotonic() - started:.1f} s "
              f"on {int(ray.cluster_resources().get('CPU', 0))} CPUs", file=sys.stderr)
    finally:
        ray.shutdown()
    if failed:
        for k, code, last in failed:
            print(f"task {k} failed (exit {code}): {last[0]}", file=sys.stderr)
        sys.exit(1)

    with open(os.path.join(out, "report.json"), "w") as f:
        subprocess.run([binary, "merge", out, "--json"], check=True, stdout=f)
    text = [binary, "merge", out] + (["--plot", plot] if plot else [])
    with open(os.path.join(out, "report.txt"), "w") as f:
        subprocess.run(text, check=True, stdout=f)
    sys.stdout.write(open(os.path.join(out, "report.txt")).read())


if __name__ == "__main__":
    main()

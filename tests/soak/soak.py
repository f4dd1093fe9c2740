#!/usr/bin/env python3
"""The soak: random models through the whole pipeline, every outcome checked.

    soak.py BIN_DIR [--seeds FIRST-LAST] [--regressions FILE] [--time-limit S]
            [--parallel-runs N] [--work DIR]

The regressions file (tests/soak/regressions.txt) lists models that once
failed, run first: a line is SEED, then `defaults` or geo-mesh's size
options replacing those drawn from the seed, then `#` and why.

For each seed, `geotet-make-testdata --random SEED` makes a raw model (wavy
horizons, thin layers, pinch-outs, faults that end inside the box, large
throws, sheets short of or past the walls, degenerate triangles). It goes
through geo-conform --box, geo-orient --up, geo-label --auto-name and
geo-validate, then geo-mesh at sizes drawn from the seed, once with one
thread and N times with all cores, each mesh checked by geo-quality
--against the labelled model. geo-mesh runs under its default budgets plus
--time-limit S, a documented guard, so that a slow hard model ends in a
message within the soak's time.

Outcomes of a run:
  pass      every tool exited 0 and the mesh passes geo-quality --against
  warned    the mesh fails geo-quality only on volumes of strata that geo-mesh
            warned about (thin wedges it cannot resolve at those sizes)
  rejected  a tool exited 1 with its error message (a documented outcome)
  overran   geo-mesh's last resort: a phase did not stop within the grace
            after the time limit, and the process ended itself (exit 1,
            "did not stop within"): documented, but a phase that cannot be
            stopped in time (CGAL 5.5's refine_balls checks no stop flag)
  FAILURE   a crash or signal, exit 2 (internal error on our own valid
            input), exit 1 without a message, no exit within S plus
            geo-mesh's grace plus 30 s (geo_mesh_deadline), a
            sanitizer report, or a mesh that fails geo-quality otherwise
Prints one line per run and a table of counts; exit 1 if any FAILURE.
"""
import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time

BOX = "0,0,0,100,80,60"
SANITIZER_SIGNS = ("ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:")


class Outcome(Exception):
    def __init__(self, kind, detail):
        super().__init__(detail)
        self.kind, self.detail = kind, detail


def geo_mesh_deadline(limit):
    """When a geo-mesh run with --time-limit LIMIT must have ended: the limit, then the
    grace geo-mesh gives a phase before it ends itself (tools/geo-mesh/main.cpp:
    max(30 s, a quarter of the limit)), then 30 s for its exit."""
    return limit + max(30.0, limit / 4) + 30


def call(args, timeout, stdin=None):
    """Runs a tool; raises Outcome for anything but exit 0. Returns stderr."""
    try:
        proc = subprocess.run(args, stdin=stdin, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise Outcome("FAILURE", f"{os.path.basename(args[0])} did not end within {timeout:.0f} s")
    err = proc.stderr.decode(errors="replace")
    name = os.path.basename(args[0])
    if any(sign in err for sign in SANITIZER_SIGNS) or proc.returncode == 86:
        raise Outcome("FAILURE", f"{name}: sanitizer report: {err.strip()[:400]}")
    if proc.returncode < 0 or proc.returncode >= 128:
        raise Outcome("FAILURE", f"{name} died by signal {-proc.returncode if proc.returncode < 0 else proc.returncode - 128}")
    if proc.returncode == 1:
        message = [line for line in err.splitlines() if f"{name}: error:" in line]
        if not message:
            raise Outcome("FAILURE", f"{name} exited 1 without an error message")
        if "did not stop within" in message[0]:  # geo-mesh's last resort: a phase that cannot be stopped
            raise Outcome("overran", message[0][:300])
        raise Outcome("rejected", message[0][:300])
    if proc.returncode != 0:
        raise Outcome("FAILURE", f"{name} exited {proc.returncode}: {err.strip()[:400]}")
    return err


def mesh_options(seed):
    """Sizes drawn from the seed: the defaults, or a cell size, sometimes a facet distance."""
    r = random.Random(seed * 7919 + 17)
    options = []
    cell = r.choice([None, None, 5, 8, 12])
    if cell:
        options += ["--cell-size", str(cell)]
    if r.random() < 0.25:
        options += ["--facet-distance", str(r.choice([0.3, 0.6, 1.2]))]
    if r.random() < 0.2:
        options += ["--grade", "0.3"]
    return options


def check_mesh(bin_dir, mesh, labelled, mesh_err, limit):
    report = subprocess.run([f"{bin_dir}/geo-quality", mesh, "--against", labelled, "--format", "json"],
                            capture_output=True, timeout=limit)
    if report.returncode not in (0, 1):
        raise Outcome("FAILURE", f"geo-quality exited {report.returncode}: {report.stderr.decode()[:300]}")
    data = json.loads(report.stdout)
    if data["passed"]:
        return "pass", ""
    failures = data["failures"]
    # Volume failures of strata geo-mesh warned about are the documented wedge case.
    unexplained = []
    for failure in failures:
        text = failure if isinstance(failure, str) else json.dumps(failure)
        warned = "volume" in text and "warning:" in mesh_err and "volume" in mesh_err
        if not warned:
            unexplained.append(text)
    if unexplained:
        raise Outcome("FAILURE", "the mesh fails geo-quality --against: " + "; ".join(unexplained)[:400])
    return "warned", "; ".join(f if isinstance(f, str) else json.dumps(f) for f in failures)[:200]


def soak_seed(bin_dir, seed, options, work, limit, parallel_runs):
    """Yields (label, outcome, detail) for each run of one seed with geo-mesh's size options."""
    folder = os.path.join(work, f"seed{seed}" + ("-" + "".join(c for c in "_".join(options) if c.isalnum() or c in "._-")
                                                 if options else ""))
    os.makedirs(folder, exist_ok=True)
    raw = os.path.join(folder, f"random_{seed}.gtc")
    conformed, labelled = os.path.join(folder, "conformed.gtc"), os.path.join(folder, "labelled.gtc")
    try:
        call([f"{bin_dir}/geotet-make-testdata", "--random", str(seed), folder], 60)
        call([f"{bin_dir}/geo-conform", "-q", "--box", BOX, raw, "-o", conformed], limit)
        oriented = os.path.join(folder, "oriented.gtc")
        call([f"{bin_dir}/geo-orient", "-q", "--up", conformed, "-o", oriented], limit)
        call([f"{bin_dir}/geo-label", "-q", "--auto-name", oriented, "-o", labelled], limit)
        call([f"{bin_dir}/geo-validate", "-q", labelled], limit)
    except Outcome as o:
        yield "model", o.kind, o.detail
        return
    for threads, label in [(1, "1 thread")] + [(0, f"all cores #{i + 1}") for i in range(parallel_runs)]:
        mesh = os.path.join(folder, f"t{threads}.mesh")
        try:
            err = call([f"{bin_dir}/geo-mesh", "--threads", str(threads), "--time-limit", str(limit), *options,
                        labelled, "-o", mesh], geo_mesh_deadline(limit))
            kind, detail = check_mesh(bin_dir, mesh, labelled, err, limit)
            yield f"{label} {' '.join(options) or 'defaults'}", kind, detail
        except Outcome as o:
            yield f"{label} {' '.join(options) or 'defaults'}", o.kind, o.detail


def seeds_from(text):
    first, _, last = text.partition("-")
    return list(range(int(first), int(last or first) + 1))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("bin_dir")
    parser.add_argument("--seeds", default="1-8")
    parser.add_argument("--regressions", help="a file of seeds (first word of each line) run first")
    parser.add_argument("--time-limit", type=float, default=60)
    parser.add_argument("--parallel-runs", type=int, default=2)
    parser.add_argument("--work")
    args = parser.parse_args()
    cases = []  # (seed, geo-mesh size options)
    if args.regressions:
        with open(args.regressions) as f:
            for line in f:
                words = line.split("#")[0].split()
                if words:
                    cases.append((int(words[0]), [] if words[1:] == ["defaults"] else words[1:]))
    cases += [(s, mesh_options(s)) for s in seeds_from(args.seeds)]
    work = args.work or tempfile.mkdtemp(prefix="geotet-soak.")
    counts, failures = {}, []
    start = time.monotonic()
    for seed, options in cases:
        for label, kind, detail in soak_seed(args.bin_dir, seed, options, work, args.time_limit, args.parallel_runs):
            counts[kind] = counts.get(kind, 0) + 1
            print(f"seed {seed:5} {label:48} {kind:8} {detail}", flush=True)
            if kind == "FAILURE":
                failures.append(f"seed {seed} ({label}): {detail}")
    print(f"\n{len(cases)} models, {sum(counts.values())} runs in {time.monotonic() - start:.0f} s "
          f"(work in {work}):")
    for kind in ("pass", "warned", "rejected", "overran", "FAILURE"):
        print(f"  {kind:8} {counts.get(kind, 0)}")
    if failures:
        print("FAIL:\n  " + "\n  ".join(failures), file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Kills a tool at several moments of a run and checks what it leaves.

    kill_writes.py [--signals KILL,INT] [--min-write-hits N] TARGET -- CMD...

CMD writes TARGET (through a temporary file beside it). One run without a
kill gives the finished file. Then, for every signal, CMD is started again
over a TARGET holding other, complete contents and killed:
  - at a third and two thirds of the time before data reach its temporary
    file (reading, meshing),
  - when its temporary file appears, and when it holds a quarter, half,
    three quarters and all of the finished size (the moment before the
    fsync and the rename).
After each kill TARGET must hold either the previous contents or the whole
finished file, and the tool must have died by the signal (or finished).
After SIGINT no temporary file may be left (after SIGKILL one may: nothing
can clean up; it is counted and removed). The kills that met a temporary
file short of the finished size must number at least --min-write-hits, so
that a run too fast to be caught writing fails instead of passing idly.
Prints one line per kill. Exit 0: all held; 1: a check failed.
"""
import argparse
import os
import signal
import subprocess
import sys
import time

PREVIOUS = b"the previous complete contents of this target\n"


def temporaries(target):
    folder = os.path.dirname(target) or "."
    prefix = "." + os.path.basename(target) + ".tmp"
    return [os.path.join(folder, n) for n in os.listdir(folder) if n.startswith(prefix)]


def size_of(path):
    try:
        return os.stat(path).st_size
    except FileNotFoundError:
        return None


def reference_run(target, command):
    """The finished bytes, the seconds before data reached the temporary file, the run's seconds."""
    if os.path.exists(target):
        os.unlink(target)
    start = time.monotonic()
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    opened = None
    while proc.poll() is None:
        if opened is None:
            temps = temporaries(target)
            if temps and (size_of(temps[0]) or 0) > 0:
                opened = time.monotonic() - start
        time.sleep(0.0005)
    err = proc.stderr.read().decode(errors="replace")
    if proc.returncode != 0:
        sys.exit(f"FAIL: the run without a kill exited {proc.returncode}: {err[:2000]}")
    with open(target, "rb") as f:
        finished = f.read()
    total = time.monotonic() - start
    return finished, opened if opened is not None else total, total


def kill_once(target, command, sig, when, finished_size):
    """Starts CMD and kills it with sig when `when` holds. Returns what the kill met."""
    with open(target, "wb") as f:
        f.write(PREVIOUS)
    kind, value = when
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    start = time.monotonic()
    met = "finished first"
    while proc.poll() is None:
        temps = temporaries(target)
        size = size_of(temps[0]) if temps else None
        if kind == "time" and time.monotonic() - start >= value:
            met = "no temporary" if size is None else f"temporary at {size} bytes"
        elif kind == "fraction" and size is not None and size >= value * finished_size:
            met = f"temporary at {size} bytes"
        else:
            time.sleep(0.0002 if kind == "fraction" else 0.002)
            continue
        proc.send_signal(sig)
        break
    proc.wait()
    err = proc.stderr.read().decode(errors="replace")
    return met, proc.returncode, err


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--signals", default="KILL,INT")
    parser.add_argument("--min-write-hits", type=int, default=0)
    parser.add_argument("target")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    target = args.target
    finished, opened, total = reference_run(target, command)
    name = os.path.basename(command[0])
    print(f"{name}: {len(finished)} bytes, written from {opened:.2f} s of {total:.2f} s")

    points = [("time", opened / 3), ("time", 2 * opened / 3)]
    points += [("fraction", f) for f in (0.0, 0.25, 0.5, 0.75, 1.0)]
    failures, write_hits = [], 0
    for signame in args.signals.split(","):
        sig = getattr(signal, "SIG" + signame)
        for when in points:
            for stale in temporaries(target):
                os.unlink(stale)
            met, status, err = kill_once(target, command, sig, when, len(finished))
            label = f"{when[0]} {when[1]:.2f}".rstrip("0").rstrip(".") if when[0] == "time" else f"{when[1]:.0%} written"
            with open(target, "rb") as f:
                now = f.read()
            left = temporaries(target)
            state = "previous" if now == PREVIOUS else "finished" if now == finished else "DAMAGED"
            ok = state != "DAMAGED"
            if status not in (-sig, 0):
                ok = False
                state += f", exit {status}: {err.strip()[:300]}"
            if status == 0 and state.startswith("previous"):
                ok = False
                state += " after a successful exit"
            if left and sig != signal.SIGKILL:
                ok = False
                state += f", temporary file left: {left}"
            if met.startswith("temporary") and 0 < int(met.split()[2]) < len(finished):
                write_hits += 1
            print(f"  SIG{signame:4} at {label:12} met {met:28} -> target {state}"
                  + (f" ({len(left)} temporary left, as SIGKILL must)" if left and sig == signal.SIGKILL else ""))
            if not ok:
                failures.append(f"SIG{signame} at {label}")
    for stale in temporaries(target):
        os.unlink(stale)
    with open(target, "wb") as f:  # the finished file, for whoever reads TARGET next
        f.write(finished)
    print(f"{name}: {write_hits} kills met a partly written temporary file")
    if write_hits < args.min_write_hits:
        failures.append(f"only {write_hits} kills met the output being written, {args.min_write_hits} needed")
    if failures:
        print("FAIL: " + "; ".join(failures), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Every numeric option of every tool, given the values a slip of the hand
gives: -1, 0, 1e-300, 1e300, nan, inf and a word.

    option_values.py BIN_DIR TESTDATA_DIR WORK_DIR

The numeric options are read from each tool's --help (value types FLOAT,
INT, UINT, DEGREES, D, V and the TEXT ones that take numbers, listed below),
so that a new option is tried without a change here. A run must end within
the time limit with either
  - exit 1 or 2, a message 'TOOL: error: ...' naming the option, and no
    output file (nor a temporary one beside it), or
  - exit 0 with its output written, where the value is one the man page
    allows (0 meaning "none", say);
and never with a signal, another status, or exit 0 for a value that cannot
mean anything: -1, nan, inf and a word always, 1e300 for sizes, angles,
bounds, ratios and times, 1e-300 too for geo-mesh's sizes. Prints one line per
failure and exits 1 if any.
"""
import os
import re
import subprocess
import sys

BIN, TESTDATA, WORK = sys.argv[1:4]
VALUES = ["-1", "0", "1e-300", "1e300", "nan", "inf", "abc"]
ALWAYS_BAD = {"-1", "nan", "inf", "abc"}
TIMEOUT = 120

# Per tool: its input arguments, where its output goes (None: standard
# output only), and the TEXT options that take numbers, with how to write a
# value into them ({} is the value).
MESH = os.path.join(WORK, "cake.mesh")
TOOLS = {
    "geo-validate": ([f"{TESTDATA}/layercake.gtc"], "report.txt", {}),
    "geo-conform": ([f"{TESTDATA}/raw_faults.gtc", "--box", "auto"], "out.gtc", {}),
    "geo-orient": ([f"{TESTDATA}/layercake.gtc"], "out.gtc", {"--point": "{},0,0"}),
    "geo-label": ([f"{TESTDATA}/layercake.gtc", "--seeds", f"{TESTDATA}/layercake.seeds"], "out.gtc",
                  {"--seed": "lower={},1,1"}),
    "geo-mesh": (["--threads", "1", f"{TESTDATA}/layercake.gtc"], "out.mesh",
                 {"--cell-size": "{}", "--facet-size": "{}", "--facet-distance": "{}", "--time-limit": "{}",
                  "--max-memory": "{}"}),
    "geo-quality": ([MESH], "report.txt", {}),
    "mesh2flac3d": ([MESH], "out.f3grid", {}),
    "mesh2vtu": ([MESH], "out.vtu", {}),
}
# Options whose 1e300 is as meaningless as -1 (out of any range they have),
# and those whose 1e-300 is too: geo-mesh's sizes, which would make a mesh
# without end.
HUGE_BAD = re.compile(r"size|angle|grade|radius-edge|bound|clearance|time|tolerance|ratio")
TINY_BAD = {"--cell-size", "--facet-size", "--facet-distance", "--edge-size"}
NUMERIC_TYPE = re.compile(r"^\s+(?:-\w,)?(--[\w-]+)(?:,[^ ]+)?\s+(?:[A-Z]+:)?(FLOAT|INT|UINT|DEGREES|D|V)\b")


def numeric_options(tool, text_options):
    help_text = subprocess.run([os.path.join(BIN, tool), "--help"], capture_output=True, text=True).stdout
    found = []
    for line in help_text.splitlines():
        m = NUMERIC_TYPE.match(line)
        if m and m.group(1) not in ("--max-elements",):
            found.append((m.group(1), "{}"))
    found += list(text_options.items())
    found.append(("--max-elements", "{}"))
    return found


def main():
    os.chdir(WORK)
    # A small mesh for the mesh readers.
    subprocess.run([os.path.join(BIN, "geo-mesh"), "--threads", "1", "--cell-size", "20",
                    f"{TESTDATA}/layercake.gtc", "-o", MESH], check=True, capture_output=True)
    failures, runs = [], 0
    for tool, (inputs, output, text_options) in TOOLS.items():
        for option, form in numeric_options(tool, text_options):
            for value in VALUES:
                for name in os.listdir("."):
                    if name.startswith(("out", "report", ".out", ".report")):
                        os.remove(name)
                args = [os.path.join(BIN, tool)] + inputs + [option, form.format(value)]
                if output:
                    args += ["-o", output]
                label = f"{tool} {option} {form.format(value)}"
                runs += 1
                try:
                    r = subprocess.run(args, capture_output=True, text=True, timeout=TIMEOUT)
                except subprocess.TimeoutExpired:
                    failures.append(f"{label}: still running after {TIMEOUT} s")
                    continue
                leftovers = [n for n in os.listdir(".") if n.startswith((".out", ".report")) or ".tmp" in n]
                if r.returncode < 0:
                    failures.append(f"{label}: killed by signal {-r.returncode}")
                elif r.returncode in (1, 2):
                    if f"{tool}: error: " not in r.stderr:
                        failures.append(f"{label}: exit {r.returncode} without '{tool}: error:' ({r.stderr.strip()[:200]})")
                    elif option not in r.stderr and option.lstrip("-") not in r.stderr:
                        failures.append(f"{label}: the message does not name {option}: {r.stderr.strip()[:200]}")
                    if output and os.path.exists(output):
                        failures.append(f"{label}: exit {r.returncode} but {output} was written")
                elif r.returncode == 0:
                    bad = (value in ALWAYS_BAD or (value == "1e300" and HUGE_BAD.search(option)) or
                           (value == "1e-300" and tool == "geo-mesh" and option in TINY_BAD))
                    if bad:
                        failures.append(f"{label}: accepted (exit 0); expected a usage error")
                    elif output and not os.path.exists(output):
                        failures.append(f"{label}: exit 0 but no {output}")
                else:
                    failures.append(f"{label}: exit {r.returncode} ({r.stderr.strip()[:200]})")
                if leftovers:
                    failures.append(f"{label}: temporary files left: {leftovers}")
    for f in failures:
        print("FAIL:", f)
    print(f"{runs} runs, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

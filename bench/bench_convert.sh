#!/usr/bin/env bash
# Benchmarks mesh2flac3d, mesh2vtu and geo-quality on a structured box of N^3
# cubes split into 6 tetrahedra each (N=55: 998,250 tetrahedra; N=77:
# 2,739,198; two strata, an interface and the boundary triangles) and on
# make_tet_grid.cpp's jittered grid of the same size (17-digit coordinates,
# as geo-mesh writes them), and prints a table: wall and CPU seconds, peak
# memory (resident set), output size, and the phases the tools time at -v:
# reading the input, and writing the output (for .f3grid, formatting plus
# the fsync and rename of the commit; for .vtu, VTK's writer, which
# compresses with zlib), each with its MB/s (input or output bytes over the
# phase's wall time), and work_s between them (geo-quality's metrics and
# summaries, mesh2flac3d's checks, faces and groups, mesh2vtu's --quality
# metrics). "-" where a tool does not time the phase (older builds).
#
# usage: bench/bench_convert.sh [BIN_DIR] [N] [BASELINE_BIN_DIR]   (default: build/bin, 55)
# With BASELINE_BIN_DIR, every run is also done with those tools, in
# interleaved rounds, and each row shows both and the ratio baseline / BIN_DIR.
# ROUNDS=3 (default 1): the fastest of that many rounds per row.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
n=${2:-55}
base=${3:-}
rounds=${ROUNDS:-1}
work=$(mktemp -d "${TMPDIR:-/tmp}/geotet-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
for dir in "$bin" ${base:+"$base"}; do
  for tool in mesh2flac3d mesh2vtu geo-quality; do
    [ -x "$dir/$tool" ] || { echo "bench_convert: $dir/$tool is missing; build it first" >&2; exit 2; }
  done
done
[ -x /usr/bin/time ] || { echo "bench_convert: /usr/bin/time is missing (Debian: time)" >&2; exit 2; }

# The box as Medit, written by Python (vertex (i,j,k) is i + s*(j + s*k)).
python3 - "$n" "$work/box.mesh" <<'EOF'
import sys
n, path = int(sys.argv[1]), sys.argv[2]
s, h = n + 1, 10.0
vid = lambda i, j, k: i + s * (j + s * k) + 1
perms = [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]
with open(path, "w") as f:
    f.write("MeshVersionFormatted 2\n# subdomain 1 lower\n# subdomain 2 upper\n# surface 1 horizon\n# surface 2 box\n")
    f.write(f"Dimension 3\nVertices\n{s ** 3}\n")
    f.write("".join(f"{i * h} {j * h} {k * h} 0\n" for k in range(s) for j in range(s) for i in range(s)))
    tris = []
    def square(a, b, c, d, ref):
        tris.append(f"{a} {b} {d} {ref}\n")
        tris.append(f"{a} {d} {c} {ref}\n")
    for a in range(n):
        for b in range(n):
            m = n // 2
            square(vid(a, b, m), vid(a + 1, b, m), vid(a, b + 1, m), vid(a + 1, b + 1, m), 1)
            for e in (0, n):
                square(vid(a, b, e), vid(a + 1, b, e), vid(a, b + 1, e), vid(a + 1, b + 1, e), 2)
                square(vid(a, e, b), vid(a + 1, e, b), vid(a, e, b + 1), vid(a + 1, e, b + 1), 2)
                square(vid(e, a, b), vid(e, a + 1, b), vid(e, a, b + 1), vid(e, a + 1, b + 1), 2)
    f.write(f"Triangles\n{len(tris)}\n")
    f.write("".join(tris))
    f.write(f"Tetrahedra\n{6 * n ** 3}\n")
    for k in range(n):
        ref = 1 if k < n // 2 else 2
        rows = []
        for j in range(n):
            for i in range(n):
                base = (i, j, k)
                for p in perms:
                    c = [0, 0, 0]
                    v = [vid(*base)]
                    for axis in p[:2]:
                        c[axis] = 1
                        v.append(vid(i + c[0], j + c[1], k + c[2]))
                    v.append(vid(i + 1, j + 1, k + 1))
                    rows.append(f"{v[0]} {v[1]} {v[2]} {v[3]} {ref}\n")
        f.write("".join(rows))
    f.write("End\n")
EOF
c++ -O2 -std=c++17 -o "$work/make_tet_grid" "$root/bench/make_tet_grid.cpp"
"$work/make_tet_grid" "$n" > "$work/grid.mesh"
tets=$((6 * n * n * n))
mb() { awk "BEGIN {printf \"%.1f\", $(stat -c %s "$1") / 1e6}"; }

# The .vtu the "from the .vtu" row reads: one, from BIN_DIR, for both builds.
"$bin/mesh2vtu" "$work/box.mesh" -o "$work/input.vtu"

# run LABEL INPUT OUTPUT TOOL ARGS...: one run of each build; keeps the
# fastest per build in $work/LABEL.<build> as "wall cpu peak_mb read_s write_s".
run() {
  local label=$1 input=$2 output=$3 tool=$4
  shift 4
  local build dir builds=(new ${base:+old})
  [ -n "${NEW_ONLY:-}" ] && builds=(new)
  for build in "${builds[@]}"; do
    dir=$bin
    [ "$build" = old ] && dir=$base
    # geo-quality exits 1 for the box's inverted tetrahedra; that is not a failure here.
    /usr/bin/time -f "TIME %e %U %S %M" "$dir/$tool" -v "$@" 2> "$work/log" > /dev/null || [ "$tool" = geo-quality ]
    local wall cpu kb read_s work_s write_s commit_s
    read -r _ wall user sys kb < <(grep '^TIME ' "$work/log")
    cpu=$(awk "BEGIN {printf \"%.2f\", $user + $sys}")
    read_s=$(sed -n 's/.*mesh read in \([0-9.]*\) s.*/\1/p' "$work/log")
    work_s=$(sed -n 's/.*\(metrics and summaries\|metrics\|zones, faces and groups\) in \([0-9.]*\) s.*/\2/p' "$work/log")
    write_s=$(sed -n 's/.*grid written in \([0-9.]*\) s.*/\1/p' "$work/log")
    commit_s=$(sed -n 's/.*committed (fsync, rename) in \([0-9.]*\) s.*/\1/p' "$work/log")
    [ -n "$write_s" ] && [ -n "$commit_s" ] && write_s=$(awk "BEGIN {print $write_s + $commit_s}")
    local line="$wall $cpu $((kb / 1024)) ${read_s:--} ${work_s:--} ${write_s:--}"
    local file="$work/$label.$build"
    if [ ! -f "$file" ] || awk "BEGIN {exit !($wall < $(cut -d' ' -f1 "$file"))}"; then echo "$line" > "$file"; fi
  done
  local out_mb=-
  [ "$output" = - ] || out_mb=$(mb "$output")
  echo "$(mb "$input") $out_mb" > "$work/$label.sizes"
}

labels=(f3grid legacy vtu vtu_quality from_vtu quality_box grid_f3grid quality_grid vtu_zlib1 vtu_lz4 vtu_none)
for ((r = 0; r < rounds; ++r)); do
  run f3grid "$work/box.mesh" "$work/box.f3grid" mesh2flac3d "$work/box.mesh" -o "$work/box.f3grid"
  run legacy "$work/box.mesh" "$work/box.flac3d" mesh2flac3d --legacy "$work/box.mesh" -o "$work/box.flac3d"
  run vtu "$work/box.mesh" "$work/box.vtu" mesh2vtu "$work/box.mesh" -o "$work/box.vtu" --surfaces "$work/box.vtp"
  run vtu_quality "$work/box.mesh" "$work/box_q.vtu" mesh2vtu --quality "$work/box.mesh" -o "$work/box_q.vtu"
  run from_vtu "$work/input.vtu" "$work/box2.f3grid" mesh2flac3d "$work/input.vtu" -o "$work/box2.f3grid"
  run quality_box "$work/box.mesh" - geo-quality "$work/box.mesh" -o "$work/box_quality.txt"
  run grid_f3grid "$work/grid.mesh" "$work/grid.f3grid" mesh2flac3d "$work/grid.mesh" -o "$work/grid.f3grid"
  run quality_grid "$work/grid.mesh" - geo-quality "$work/grid.mesh" -o "$work/grid_quality.txt"
  # mesh2vtu's --compression (BIN_DIR only: older builds have no such option).
  for c in "zlib1 --compression-level 1" "lz4 --compression lz4" "none --compression none"; do
    read -r name args <<<"$c"
    # shellcheck disable=SC2086
    NEW_ONLY=1 run "vtu_$name" "$work/box.mesh" "$work/box_$name.vtu" mesh2vtu "$work/box.mesh" -o "$work/box_$name.vtu" $args
  done
done

title() {
  case $1 in
    f3grid) echo "mesh2flac3d (.f3grid)" ;;
    legacy) echo "mesh2flac3d --legacy (.flac3d)" ;;
    vtu) echo "mesh2vtu --surfaces" ;;
    vtu_quality) echo "mesh2vtu --quality" ;;
    from_vtu) echo "mesh2flac3d from the .vtu" ;;
    quality_box) echo "geo-quality" ;;
    grid_f3grid) echo "grid: mesh2flac3d (.f3grid)" ;;
    quality_grid) echo "grid: geo-quality" ;;
    vtu_zlib1) echo "mesh2vtu --compression-level 1" ;;
    vtu_lz4) echo "mesh2vtu --compression lz4" ;;
    vtu_none) echo "mesh2vtu --compression none" ;;
  esac
}
rate() {
  if [ "$1" = - ] || [ "$2" = - ]; then echo -; else awk "BEGIN {printf \"%.0f\", $1 / ($2 > 0 ? $2 : 1e-9)}"; fi
}

echo "box of $n^3 cubes: $tets tetrahedra, input $(mb "$work/box.mesh") MB (Medit); grid: make_tet_grid $n," \
  "$(mb "$work/grid.mesh") MB; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), fastest of $rounds round(s)"
# One format for the header and the rows.
cells() {
  # shellcheck disable=SC2059
  printf '%-30s %7s %6s %7s %6s %6s %6s %8s %6s %7s %8s' "$@"
}
cells run seconds cpu_s peak_MB in_MB out_MB read_s read_MBs work_s write_s write_MBs
[ -n "$base" ] && printf ' | %7s %6s %7s %8s %9s' base_s cpu_s peak_MB read_MBs write_MBs
echo
for label in "${labels[@]}"; do
  read -r in_mb out_mb < "$work/$label.sizes"
  read -r wall cpu peak read_s work_s write_s < "$work/$label.new"
  cells "$(title "$label")" "$wall" "$cpu" "$peak" "$in_mb" "$out_mb" "$read_s" "$(rate "$in_mb" "$read_s")" \
    "$work_s" "$write_s" "$(rate "$out_mb" "$write_s")"
  if [ -n "$base" ] && [ -f "$work/$label.old" ]; then
    read -r bwall bcpu bpeak bread_s _ bwrite_s < "$work/$label.old"
    printf ' | %7s %6s %7s %8s %9s  x%s' "$bwall" "$bcpu" "$bpeak" "$(rate "$in_mb" "$bread_s")" \
      "$(rate "$out_mb" "$bwrite_s")" "$(awk "BEGIN {printf \"%.2f\", $bwall / $wall}")"
  fi
  echo
done

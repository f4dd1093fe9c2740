# Shared by the geo-mesh benchmarks (bench_mesh.sh, bench_ring.sh,
# bench_tetgen_rate.sh): run one geo-mesh configuration and print its table
# row; TetGen's volume bound for a similar count. Expects BIN, MODEL, WORK and
# SIZE (empty: the model's default sizes) to be set by the caller.

have_time=false
[ -x /usr/bin/time ] && /usr/bin/time -v true >/dev/null 2>&1 && have_time=true

# run NAME ARGS...: meshes $MODEL, leaves geo-mesh's messages in $WORK/NAME.err
# and /usr/bin/time's in $WORK/NAME.time. With REPEAT=N, N runs and the
# fastest kept: on a shared machine the fastest of a few runs is the least
# disturbed one (the runs of one configuration write the same mesh).
run() {
  local name=$1; shift
  local start end best="" i
  local size=()
  [ -n "${SIZE:-}" ] && size=(--cell-size "$SIZE")
  for ((i = 0; i < ${REPEAT:-1}; i++)); do
    start=$(date +%s.%N)
    if $have_time; then
      /usr/bin/time -v -o "$WORK/$name.time.try" "$BIN/geo-mesh" -v "${size[@]}" "$@" "$MODEL" \
        -o "$WORK/$name.mesh" 2>"$WORK/$name.err.try" || true
    else
      "$BIN/geo-mesh" -v "${size[@]}" "$@" "$MODEL" -o "$WORK/$name.mesh" 2>"$WORK/$name.err.try" || true
      : >"$WORK/$name.time.try"
    fi
    end=$(date +%s.%N)
    if [ -z "$best" ] || awk -v a="$start" -v b="$end" -v best="$best" 'BEGIN { exit !(b - a < best) }'; then
      best=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')
      echo "$start $end" >"$WORK/$name.wall"
      mv "$WORK/$name.err.try" "$WORK/$name.err"
      mv "$WORK/$name.time.try" "$WORK/$name.time"
    fi
  done
  rm -f "$WORK/$name.err.try" "$WORK/$name.time.try"
}

# The table's header and one row per run (a failed run shows its error).
header() {
  printf "| %-34s | %8s | %8s | %8s | %7s | %6s | %6s | %6s | %8s | %8s |\n" \
    "run" "wall s" "tets" "tets/s" "peak" "min dh" "max dh" "<10 dg" "off hard" "worst %"
  printf "|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n" "------------------------------------" "----------" "----------" \
    "----------" "---------" "--------" "--------" "--------" "----------" "----------"
}

row() {
  local name=$1 label=$2
  local err=$WORK/$name.err
  awk -v label="$label" -v wall="$(cat "$WORK/$name.wall")" -v timefile="$WORK/$name.time" '
    BEGIN {
      split(wall, w, " "); seconds = w[2] - w[1]; peak = "n/a"; worst = 0; off = 0
      while ((getline line < timefile) > 0)
        if (line ~ /Maximum resident set size/) { n = split(line, f, " "); peak = sprintf("%.0f MB", f[n] / 1024) }
    }
    /tetrahedra, .* triangles, .* feature edges in/ {
      tets = $4
      match($0, /dihedral angles [0-9.]+ to [0-9.]+/); split(substr($0, RSTART, RLENGTH), d, " ")
      lo = d[3]; hi = d[5]
      match($0, /[0-9]+ tetrahedra under 10/); split(substr($0, RSTART, RLENGTH), u, " "); under = u[1]
    }
    # Tetrahedra under 10 or over 170 degrees away from the hard places that bound them (geo-mesh -v).
    /tetrahedra under 10 or over 170 degrees:/ {
      if ($0 ~ /none elsewhere/) off = 0
      else { match($0, /; [0-9]+ elsewhere/); split(substr($0, RSTART, RLENGTH), o, " "); off = o[2] }
    }
    /: volume .*, error .* percent/ {
      e = $(NF - 1); if (e < 0) e = -e; if (e + 0 > worst + 0) worst = e
    }
    END {
      printf "| %-34s | %8.1f | %8s | %8.0f | %7s | %6s | %6s | %6s | %8s | %8.3f |\n",
        label, seconds, tets, tets / seconds, peak, lo, hi, under, off, worst
    }' "$err"
}


# volume_errors NAME...: each stratum's volume error per run.
volume_errors() {
  echo "Volume error per stratum (percent; mesh against the volume its surfaces enclose):"
  for name in "$@"; do
    printf "  %-9s" "$name:"
    grep -E ": volume .*, error .* percent" "$WORK/$name.err" | sed -E "s/.*stratum [0-9]+ '([^']*)'.*error ([-0-9.]+) percent/\1 \2/" |
      tr '\n' ' '
    echo
  done
}

# phases NAME...: seconds per phase per run ("output": building CGAL's
# domain and converting its mesh to ours; "check": the self-check).
phases() {
  echo "Phases (seconds):"
  for name in "$@"; do
    printf "  %-9s" "$name:"
    grep -E "^geo-mesh: (thickness|features|protection|refinement|odt|lloyd|perturb|exude|output|improve|check): [0-9.]+ s," "$WORK/$name.err" |
      sed -E 's/^geo-mesh: ([a-z]+): ([0-9.]+) s.*/\1 \2/' | tr '\n' ' '
    echo
  done
}

# tetgen_bound TETS: writes $WORK/tg.poly from $MODEL (its surfaces and
# regions) and prints a TetGen volume bound (-a) that gives about TETS
# tetrahedra: the model's volume over TETS, scaled after one run by how many
# TetGen made (-a bounds the largest volume, so it makes about twice as many,
# and its rate per tetrahedron depends on the count).
tetgen_bound() {
  local tets=$1 volume bound made
  volume=$(awk '{ v += $2 } END { print v }' "${MODEL%.gtc}.volumes")
  bound=$(awk -v v="$volume" -v n="$tets" 'BEGIN { printf "%.6g", v / n }')
  python3 "$here/bench/tetgen_compare.py" poly "$MODEL" "$WORK/tg.poly"
  tetgen -pq1.414AQ -a"$bound" "$WORK/tg.poly" >/dev/null 2>&1
  made=$(awk 'NR == 1 { print $1 }' "$WORK/tg.1.ele")
  awk -v b="$bound" -v made="$made" -v n="$tets" 'BEGIN { printf "%.6g", b * made / n }'
}

#!/usr/bin/env bash
# Full comma2k19 scale: synth writes 2019 one-minute segments (the dataset's size), then ingest,
# align and label read them. Prints wall time, CPU time, peak memory and output size per step, for
# a small baseline run and the full run in the same command (this machine is shared: compare the
# per-segment ratios, not the absolute times).
#   bench/full_scale.sh [SEGMENTS=2019] [WORK_DIR=/tmp/gnssguard-full-scale] [BASELINE_SEGMENTS=20]
# Needs about 1 MB of disk per segment for the tree and 1.5 MB for the HDF5 files (about 5 GB in all).
set -euo pipefail
segments=${1:-2019}
work=${2:-/tmp/gnssguard-full-scale}
baseline=${3:-20}
bin=$(cd "$(dirname "$0")/.." && pwd)/build/bin
[[ -x $bin/gnssguard-synth ]] || { echo "full_scale.sh: build first (make build): $bin/gnssguard-synth missing" >&2; exit 2; }

needed_kb=$(( (segments + baseline) * 2600 ))
mkdir -p "$work"
free_kb=$(df -Pk "$work" | awk 'NR==2 {print $4}')
if (( free_kb < needed_kb )); then
  echo "full_scale.sh: $work has $((free_kb / 1024)) MB free, $((needed_kb / 1024)) MB needed" >&2
  exit 2
fi

results=$work/results.tsv
: > "$results"
# step name, segment count, then the command; GNU time writes "wall cpu_user cpu_sys max_rss_kb".
measure() {
  local step=$1 count=$2 output=$3; shift 3
  /usr/bin/time -f "%e %U %S %M" -o "$work/time.txt" "$@" > "$work/$step-$count.log" 2>&1 ||
    { echo "full_scale.sh: $step on $count segments failed; see $work/$step-$count.log" >&2; tail -3 "$work/$step-$count.log" >&2; exit 1; }
  local size_mb
  size_mb=$(du -sm "$output" | cut -f1)
  read -r wall user sys rss < "$work/time.txt"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$step" "$count" "$wall" "$(echo "$user + $sys" | bc)" "$rss" "$size_mb" "$sys" >> "$results"
  printf '%-7s %5d segments: %8.1f s wall, peak %6.1f MB\n' "$step" "$count" "$wall" "$(echo "$rss / 1024" | bc -l)"
}

for count in "$baseline" "$segments"; do
  dir=$work/n$count
  rm -rf "$dir"
  mkdir -p "$dir"
  measure synth "$count" "$dir/tree" "$bin/gnssguard-synth" --out "$dir/tree" --segments "$count" --seed 1
  measure ingest "$count" "$dir/ingest.h5" "$bin/gnssguard-ingest" --data "$dir/tree" --out "$dir/ingest.h5"
  measure align "$count" "$dir/align.h5" "$bin/gnssguard-align" --ingest "$dir/ingest.h5" --out "$dir/align.h5"
  measure label "$count" "$dir/label.h5" "$bin/gnssguard-label" --align "$dir/align.h5" --out "$dir/label.h5"
done

echo
echo "| step | segments | wall s | CPU s (of which kernel) | CPU ms per segment | peak RSS MB | output MB |"
echo "|---|---|---|---|---|---|---|"
awk -F'\t' '{ printf "| %s | %d | %.1f | %.1f (%.1f) | %.1f | %.1f | %d |\n", $1, $2, $3, $4, $7, 1000 * $4 / $2, $5 / 1024, $6 }' "$results"
echo
echo "CPU per segment, full run / baseline run (1.0 = linear in the number of segments):"
awk -F'\t' -v base="$baseline" -v full="$segments" '
  $2 == base { b[$1] = $4 / $2; rb[$1] = $5 }
  $2 == full { f[$1] = $4 / $2; rf[$1] = $5 }
  END { for (s in f) printf "  %-7s CPU/segment x%.2f, peak memory x%.2f\n", s, f[s] / b[s], rf[s] / rb[s] }' "$results"
echo "Results in $results; remove $work when done."

#!/usr/bin/env bash
# The whole experiment at comma2k19's size: bench/full-scale.toml (paper.toml with 2019 one-minute
# segments, split 0.6 / 0.2, one evaluation seed, two drift scenarios) run stage by stage, each stage
# its own `gnssguard run --from S --until S` under GNU time. Prints every stage's wall time, CPU time
# and peak memory (the stage's process: the driver that starts it is a few MB) as a table, and exits
# 1 when a stage peaks above the limit (docs/performance.md, "Full comma2k19 scale").
#   bench/full_scale.sh [--segments N] [--scenarios N] [--limit-mb MB] [--work DIR] [--keep]
#     --segments N   synthetic segments (default 2019)
#     --scenarios N  N drift scenarios more, at onsets spread over the test segments (default 0), as
#                    a many-onset run scores them
#     --limit-mb MB  peak memory allowed per stage (default $GNSSGUARD_STAGE_LIMIT_MB, else 1024)
#     --work DIR     scratch folder (default /tmp/gnssguard-full-scale); removed at the end unless --keep
# Needs about 2.5 MB of disk per segment (about 5 GB for 2019) and, on 2 cores, about 3 minutes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
segments=2019
scenarios=0
limit_mb=${GNSSGUARD_STAGE_LIMIT_MB:-1024}
work=/tmp/gnssguard-full-scale
keep=0
while (( $# > 0 )); do
  case $1 in
    --segments) segments=$2; shift 2 ;;
    --scenarios) scenarios=$2; shift 2 ;;
    --limit-mb) limit_mb=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "full_scale.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
for value in "$segments" "$scenarios" "$limit_mb"; do
  [[ $value =~ ^[0-9]+$ ]] || { echo "full_scale.sh: $value is not a whole number" >&2; exit 2; }
done
(( segments >= 20 )) || { echo "full_scale.sh: --segments must be at least 20" >&2; exit 2; }
bin=$root/build/bin
[[ -x $bin/gnssguard ]] ||
  { echo "full_scale.sh: build first (make build): $bin/gnssguard missing" >&2; exit 2; }

needed_kb=$(( segments * 2600 ))
mkdir -p "$work"
free_kb=$(df -Pk "$work" | awk 'NR==2 {print $4}')
if (( free_kb < needed_kb )); then
  echo "full_scale.sh: $work has $((free_kb / 1024)) MB free, $((needed_kb / 1024)) MB needed" >&2
  exit 2
fi
(( keep )) || trap 'rm -rf "$work/out" "$work/reports"' EXIT

# The manifest: bench/full-scale.toml with the segment count, then the extra scenarios. The test
# split is the last 20 % of the fixes, so segments from 82 % of the count on are test driving.
manifest=$work/full-scale.toml
sed "s/^segments = 2019 /segments = $segments /" "$root/bench/full-scale.toml" > "$manifest"
grep -q "^segments = $segments " "$manifest" || { echo "full_scale.sh: cannot set segments" >&2; exit 2; }
first_test=$(( segments * 82 / 100 ))
for (( k = 0; k < scenarios; ++k )); do
  segment=$(( first_test + (k * 7919) % (segments - first_test) ))
  onset_s=$(( 5 + (k * 13) % 45 ))
  printf '\n[[attack-inject.scenario]]\nname = "drift_%d"\ntype = "drift"\n' "$k" >> "$manifest"
  printf 'rate_mps = %s\nsegment = %d\nonset_s = %d.0\n' "$(( k % 2 )).5" "$segment" "$onset_s" >> "$manifest"
done

results=$work/results.tsv
: > "$results"
stages=$(sed -n 's/^stages = \[\(.*\)\]/\1/p' "$manifest" | tr -d '"' | tr ',' ' ')
cd "$root"  # the manifest's roads and routes resolve from the repository
for stage in $stages; do
  log=$work/$stage.log
  /usr/bin/time -f "%e %U %S %M" -o "$work/time.txt" "$bin/gnssguard" run "$manifest" --out "$work/out" \
    --reports "$work/reports" --from "$stage" --until "$stage" > "$log" 2>&1 ||
    { echo "full_scale.sh: $stage failed; see $log" >&2; tail -5 "$log" >&2; exit 1; }
  read -r wall user sys rss_kb < "$work/time.txt"
  printf '%s\t%s\t%s\t%s\n' "$stage" "$wall" "$(echo "$user + $sys" | bc)" "$rss_kb" >> "$results"
  printf '%-14s %7.1f s wall, peak %7.1f MB\n' "$stage" "$wall" "$(echo "$rss_kb / 1024" | bc -l)"
done

echo
tables=$(grep -c '^\[\[attack-inject.scenario\]\]' "$manifest")
echo "$segments segments, $tables scenario tables; limit $limit_mb MB per stage"
echo "| stage | wall s | CPU s | peak RSS MB |"
echo "|---|---|---|---|"
awk -F'\t' '{ printf "| %s | %.1f | %.1f | %.0f |\n", $1, $2, $3, $4 / 1024; wall += $2; cpu += $3 }
  END { printf "| all | %.1f | %.1f | |\n", wall, cpu }' "$results"
over=$(awk -F'\t' -v limit="$limit_mb" '$4 / 1024 > limit { printf "%s (%.0f MB) ", $1, $4 / 1024 }' \
  "$results")
if [[ -n $over ]]; then
  echo "full_scale.sh: over the $limit_mb MB limit: $over" >&2
  exit 1
fi
echo "Every stage under $limit_mb MB. Results in $results."

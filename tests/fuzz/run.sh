#!/usr/bin/env bash
# Builds the libFuzzer targets in the sanitised clang build (build-asan), seeds each corpus from real
# files (the comma2k19 example segment in data/comma2k19-example, experiments/*.toml, data/routes,
# tests/data/bad, tests/fuzz/csv_seeds) and runs every target for FUZZ_SECONDS. Fails when a target
# reports a crash, a timeout (hang), a leak or a sanitizer error; the reproducer is left in
# $FUZZ_BUILD/findings/<target>/ and becomes a regression test (tests/reliability/fuzz_regression_test.cpp).
#   FUZZ_SECONDS=60 tests/fuzz/run.sh      every target, 60 s each (make fuzz)
#   FUZZ_SECONDS=15 tests/fuzz/run.sh      the CI pass (make test-fuzz)
#   FUZZ_TARGETS="route" tests/fuzz/run.sh some targets only
#   FUZZ_SEED=1 tests/fuzz/run.sh          libFuzzer's random seed (default: a new one each run;
#                                          the CI pass fixes it, so that a red CI run can be replayed)
set -euo pipefail
cd "$(dirname "$0")/../.."
repo_dir=$(pwd)

seconds=${FUZZ_SECONDS:-60}
build_dir=${FUZZ_BUILD:-build-asan}
jobs=${JOBS:-2}
targets=${FUZZ_TARGETS:-"npy manifest route hdf5_schema csv"}
seed_option=()
if [[ -n ${FUZZ_SEED:-} ]]; then seed_option=(-seed="$FUZZ_SEED"); fi
data_dir=${GNSSGUARD_EXAMPLE_DATA:-$repo_dir/data/comma2k19-example}

# The one sanitised build (cmake/sanitized.cmake), shared with make test-asan: when that ran first
# on the same commit (make test), this configures nothing new and builds nothing.
cmake -C cmake/sanitized.cmake -S . -B "$build_dir" > "$build_dir.configure.log" 2>&1 ||
  { cat "$build_dir.configure.log"; exit 1; }
build_targets=(fuzz_hdf5_schema_seed)
for target in $targets; do build_targets+=("fuzz_$target"); done
nice cmake --build "$build_dir" -j"$jobs" --target "${build_targets[@]}"

corpus=$build_dir/corpus
seed_corpus() {
  local target=$1 dir=$corpus/$1
  mkdir -p "$dir"
  case $target in
    npy) tests/fuzz/make_corpus.sh "$dir" "$data_dir" > /dev/null ;;
    manifest)
      for file in experiments/*.toml tests/data/bad/manifests/*.toml; do cp "$file" "$dir/$(basename "$file")"; done ;;
    route)
      # The first byte picks the format (0 KML, 1 GPX, 2 CSV); the rest is the file.
      for file in data/routes/*.kml; do { printf '\x00'; cat "$file"; } > "$dir/$(basename "$file")"; done
      for file in tests/data/bad/routes/*; do
        case $file in *.kml) format='\x00' ;; *.gpx) format='\x01' ;; *) format='\x02' ;; esac
        { printf "$format"; cat "$file"; } > "$dir/$(basename "$file")"
      done
      { printf '\x01'; printf '<gpx><trk><trkseg><trkpt lat="37.4" lon="-122.1"/><trkpt lat="37.5" lon="-122.2"/></trkseg></trk></gpx>'; } > "$dir/track.gpx"
      { printf '\x02'; printf 'name,latitude,longitude\na,37.4,-122.1\nb,37.5,-122.2\n'; } > "$dir/route.csv" ;;
    hdf5_schema) "$build_dir/fuzz_hdf5_schema_seed" "$data_dir" "$dir" ;;
    csv) cp tests/fuzz/csv_seeds/*.csv "$dir/" ;;
  esac
}

mkdir -p "$build_dir/findings"
summary=$build_dir/fuzz-summary.txt
: > "$summary"
failed=0
for target in $targets; do
  seed_corpus "$target"
  findings=$build_dir/findings/$target
  mkdir -p "$findings"
  dictionary=()
  if [[ -f tests/fuzz/$target.dict ]]; then dictionary=(-dict="tests/fuzz/$target.dict"); fi
  log=$build_dir/fuzz-$target.log
  echo "fuzz_$target: ${seconds} s from $(ls "$corpus/$target" | wc -l) corpus files"
  status=0
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb: a 2 GB allocation is a finding too.
  nice "$build_dir/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$findings/" "${seed_option[@]}" "${dictionary[@]}" "$corpus/$target" > "$log" 2>&1 || status=$?
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [[ $status -ne 0 ]]; then
    failed=1
    echo "fuzz_$target: FINDING (exit $status), reproducer in $findings/, log $log"
    grep -E "ERROR|SUMMARY|==[0-9]+==" "$log" | head -5 || true
  fi
  printf '%s\t%s executions\t%s s\texit %s\n' "fuzz_$target" "${executions:-0}" "$seconds" "$status" | tee -a "$summary"
done
exit $failed

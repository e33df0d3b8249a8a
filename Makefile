# gnssguard: the two commands of the README (make demo, make test) and their parts.
# Each target installs what is missing first, so both work on a fresh Debian 12 machine.
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= 2
MANIFEST   ?= experiments/paper.toml

.PHONY: all deps configure build build-stages demo test test-release test-asan test-fuzz test-slurm bench fuzz tidy \
        format-check clean

all: build

deps:
	@bash scripts/install-deps.sh

# BENCH: whether the build compiles the benchmarks (make build and make bench do; make test does not).
BENCH ?= ON
configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGNSSGUARD_BUILD_BENCH=$(BENCH) > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

# Everything: the library, the stages, the tests and the benchmarks.
build: configure
	@cmake --build $(BUILD) -j$(JOBS)

# The stage executables and the driver only: what `make demo` runs.
build-stages: configure
	@cmake --build $(BUILD) -j$(JOBS) --target stages

# The paper's reproduction on the synthetic default data, end to end.
demo: build-stages
	@$(BUILD)/bin/gnssguard run $(MANIFEST)
	@echo "report: $$(pwd)/reports/paper/index.html (Markdown: reports/paper/report.md)"

# The formatting first (seconds), then the whole suite in Release, then the parser and end-to-end
# tests again under ASan+UBSan, then a short bounded fuzzing pass over every parser, then the Slurm
# executor on a local one-node cluster.
test: format-check test-release test-asan test-fuzz test-slurm

# Every tracked C++ file as clang-format (.clang-format) would write it; lists the files that differ.
format-check: deps
	@bash scripts/format-check.sh

# No test runs a benchmark, so the suite's build leaves them out (make bench builds and runs them).
test-release: BENCH = OFF
test-release: build
	@ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS) --timeout 600

# Parsers, file I/O and the end-to-end runs (which run the sanitized stage executables) under
# ASan+UBSan, in the one sanitised clang build (cmake/sanitized.cmake) that the fuzz targets share:
# they are built here too, from the same library objects, so test-fuzz builds nothing.
ASAN_LABELS  = core|io|ingest|align|label|experiment|attack|pipeline|reliability
ASAN_TARGETS = test_core test_io test_ingest test_align test_label test_experiment test_attack test_pipeline test_reliability \
               gnssguard gnssguard-synth gnssguard-ingest gnssguard-align gnssguard-label gnssguard-train \
               gnssguard-evaluate gnssguard-attack-inject gnssguard-detect gnssguard-report
FUZZ_TARGETS = fuzz_npy fuzz_manifest fuzz_route fuzz_hdf5_schema fuzz_csv fuzz_hdf5_schema_seed
test-asan: deps
	@bash scripts/install-deps.sh --clang
	@cmake -C cmake/sanitized.cmake -S . -B $(ASAN_BUILD) > $(ASAN_BUILD).configure.log 2>&1 || \
	  (cat $(ASAN_BUILD).configure.log; exit 1)
	@cmake --build $(ASAN_BUILD) -j$(JOBS) --target $(ASAN_TARGETS) $(FUZZ_TARGETS)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j$(JOBS) --timeout 900 -L '$(ASAN_LABELS)'

# The tests labelled slurm on a one-node Slurm cluster of this machine (scripts/slurm-local.sh),
# started first and stopped afterwards whatever the tests gave. Needs root; elsewhere skipped.
test-slurm: BENCH = OFF
test-slurm: build
	@if [ "$$(id -u)" != 0 ]; then echo "test-slurm: skipped: a local Slurm cluster needs root (scripts/slurm-local.sh)"; exit 0; fi; \
	bash scripts/slurm-local.sh start && \
	GNSSGUARD_REQUIRE_SLURM=1 ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS) --timeout 600 -L slurm; \
	status=$$?; bash scripts/slurm-local.sh stop; exit $$status

bench: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGNSSGUARD_BUILD_BENCH=ON > /dev/null
	@cmake --build $(BUILD) -j$(JOBS)
	@for b in $(BUILD)/bin/bench_*; do echo "== $$b"; $$b; done

# Every libFuzzer target for FUZZ_SECONDS each (the sanitised build; see tests/fuzz/run.sh).
FUZZ_SECONDS ?= 60
fuzz:
	@bash scripts/install-deps.sh --clang
	@FUZZ_BUILD=$(ASAN_BUILD) FUZZ_SECONDS=$(FUZZ_SECONDS) JOBS=$(JOBS) bash tests/fuzz/run.sh

# The CI pass: each target for 15 s from its seeded corpus, with a fixed libFuzzer seed so that a
# failing pass can be replayed; `make fuzz` explores anew.
test-fuzz:
	@bash scripts/install-deps.sh --clang
	@FUZZ_BUILD=$(ASAN_BUILD) FUZZ_SECONDS=15 FUZZ_SEED=1 JOBS=$(JOBS) bash tests/fuzz/run.sh

# clang-tidy's bugprone checks (.clang-tidy) on the pipeline library, from the Release build's
# compile_commands.json; any finding fails.
tidy: build
	@bash scripts/install-deps.sh --clang
	@JOBS=$(JOBS) bash scripts/run-tidy.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(BUILD).configure.log $(ASAN_BUILD).configure.log

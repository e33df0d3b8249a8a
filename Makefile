# gnssguard: the two commands of the README (make demo, make test) and their parts.
# Each target installs what is missing first, so both work on a fresh Debian 12 machine.
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= 2
MANIFEST   ?= experiments/paper.toml

.PHONY: all deps build demo test test-release test-asan bench fuzz clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)
	@cmake --build $(BUILD) -j$(JOBS)

# The paper's reproduction on the synthetic default data, end to end.
demo: build
	@$(BUILD)/bin/gnssguard run $(MANIFEST)
	@echo "report: $$(pwd)/reports/paper/index.html (Markdown: reports/paper/report.md)"

# The whole suite in Release, then the parser and end-to-end tests again under ASan+UBSan.
test: test-release test-asan

test-release: build
	@ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS) --timeout 600

# Parsers, file I/O and the end-to-end runs (which run the sanitized stage executables); -O1 -g1
# keeps the sanitized build quick.
ASAN_LABELS  = core|io|ingest|align|label|experiment|attack|pipeline
ASAN_TARGETS = test_core test_io test_ingest test_align test_label test_experiment test_attack test_pipeline \
               gnssguard gnssguard-synth gnssguard-ingest gnssguard-align gnssguard-label gnssguard-train \
               gnssguard-evaluate gnssguard-attack-inject gnssguard-detect gnssguard-report
test-asan: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DGNSSGUARD_SANITIZE=ON \
	  -DGNSSGUARD_BUILD_BENCH=OFF > $(ASAN_BUILD).configure.log 2>&1 || (cat $(ASAN_BUILD).configure.log; exit 1)
	@cmake --build $(ASAN_BUILD) -j$(JOBS) --target $(ASAN_TARGETS)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j$(JOBS) --timeout 900 -L '$(ASAN_LABELS)'

bench: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGNSSGUARD_BUILD_BENCH=ON > /dev/null
	@cmake --build $(BUILD) -j$(JOBS)
	@for b in $(BUILD)/bin/bench_*; do echo "== $$b"; $$b; done

fuzz:
	@bash scripts/install-deps.sh --extras
	@bash fuzz/run.sh

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(BUILD).configure.log $(ASAN_BUILD).configure.log

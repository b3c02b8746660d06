# Thin wrapper around CMake. `make run` and `make test` are the two commands a
# fresh Debian 12 machine needs; both install missing packages first.
BUILD_DIR  ?= build
ASAN_DIR   ?= build-asan
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)
SCENARIO   ?= scenarios/paper/tmw_961_uniaxial_crm1.2.json
OUT        ?= out/tmw_961_uniaxial

.PHONY: deps configure build run test test-asan fuzz tidy format format-check clean study calibrate-all calibration-progress

deps:
	./scripts/install-deps.sh

configure: deps
	cmake --preset release -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	$(BUILD_DIR)/bin/pelletdem run $(SCENARIO) --out $(OUT) --threads $(JOBS) --overwrite

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS) -LE long

test-asan: deps
	cmake --preset asan -B $(ASAN_DIR)
	cmake --build $(ASAN_DIR) -j $(JOBS)
	ctest --test-dir $(ASAN_DIR) --output-on-failure -j $(JOBS) -LE long

# libFuzzer over every parser (tests/fuzz/README.md): FUZZ_SECONDS per target (default 600),
# each from its seed corpus; a finding stops with the input's path (then add it to the corpus).
FUZZ_SECONDS ?= 600
FUZZ_DIR     ?= build-fuzz
fuzz: deps
	./scripts/install-deps.sh clang libclang-rt-14-dev
	cmake --preset fuzz -B $(FUZZ_DIR)
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target pelletdem_fuzz
	./tests/fuzz/run_fuzzers.sh $(FUZZ_DIR) $(FUZZ_SECONDS)

# clang-tidy with the curated checks of .clang-tidy over our own sources (installs clang-tidy
# from Debian if missing; about 30 s per file on this 2-core machine, so not part of .ci/run).
tidy: build
	./scripts/install-deps.sh clang-tidy
	find core plugins apps -name '*.cpp' | xargs clang-tidy -p $(BUILD_DIR) --quiet \
	  --extra-arg=-Wno-unknown-warning-option --warnings-as-errors='*'

format:
	find core plugins apps python tests examples -name '*.cpp' -o -name '*.hpp' | xargs clang-format -i

# Fails naming each file that clang-format would change (.ci/run runs it).
format-check: deps
	find core plugins apps python tests examples -name '*.cpp' -o -name '*.hpp' | xargs clang-format --dry-run -Werror

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR)

# The paper reproduction study: 40 paper scenarios plus 4 sensitivity runs (about 4 h on 2 cores;
# the ten CRM 1.2 runs take about 1 h), reusing finished runs; writes docs/reproduction.md.
study: build
	python3 scripts/reproduction_study.py --pelletdem $(BUILD_DIR)/bin/pelletdem --threads $(JOBS) --reuse --sensitivity

# Calibrates every pellet of scenarios/calibration/ (Table 4 on the 961 packing; about 1.5 h
# each on 2 cores), reusing finished runs (those of out/calibration/ and the ones an earlier
# session kept in docs/calibration/progress/), and collects the results into docs/calibration/.
# `make calibration-progress` keeps the finished runs of unfinished calibrations for the next
# session (scripts/save_calibration_progress.py).
calibrate-all: build
	for f in scenarios/calibration/*.json; do \
	  name=$$(basename $$f .json); reuse=""; \
	  if [ -d docs/calibration/progress/$$name ]; then reuse="--reuse docs/calibration/progress/$$name"; fi; \
	  $(BUILD_DIR)/bin/pelletdem calibrate $$f --out out/calibration/$$name --jobs $(JOBS) $$reuse || exit 1; \
	done
	python3 scripts/collect_calibration.py

calibration-progress:
	python3 scripts/save_calibration_progress.py

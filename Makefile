# Front door. `make demo` and `make test` are all the setup a fresh Debian 12 machine needs:
# each installs missing packages, configures and builds (Release, ccache), then runs.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# ccache keys on paths relative to the checkout, so clones in other folders share the cache.
export CCACHE_BASEDIR ?= $(CURDIR)

.PHONY: all deps configure build test demo bench fuzz format clean

all: build

deps:
	@bash deploy/install-deps.sh

configure: deps
	@if [ ! -f $(BUILD)/build.ninja ]; then \
	  cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	        -DCMAKE_CXX_COMPILER_LAUNCHER=ccache $(CMAKE_FLAGS); \
	fi

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# A whole mission as separate processes over LCM (see README, Demo), watched on the dashboard at
# $(HTTP) (the control token in $(BUILD)/demo/http-token); the demo keeps its multicast in a
# private network namespace itself when it must. The plan alone is `aerie plan`, the
# deterministic one-process run `aerie demo --lockstep`.
HTTP ?= 127.0.0.1:8080
demo: build
	$(BUILD)/bin/aerie demo --out $(BUILD)/demo --http $(HTTP)

# Every fuzz target under libFuzzer with ASan and UBSan (clang, its own build folder) for
# FUZZ_SECONDS each, FUZZ_JOBS at a time (FUZZ_TARGETS: some of them, e.g. "rtcm_framer"); `make
# test` runs the same targets over their corpora (fuzz/README.md).
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_JOBS ?= $(JOBS)
FUZZ_TARGETS ?=
fuzz: deps
	@if [ ! -f $(FUZZ_BUILD)/build.ninja ]; then \
	  cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	        -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DAERIE_LIBFUZZER=ON \
	        -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"; \
	fi
	cmake --build $(FUZZ_BUILD) --target $(if $(FUZZ_TARGETS),$(addsuffix _fuzz,$(FUZZ_TARGETS)),aerie_fuzz) -j $(JOBS)
	bash fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_JOBS) "$(FUZZ_TARGETS)"

bench: build
	$(BUILD)/bin/protocol_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/rtcm_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/semaphore_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/coverage_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/fleet_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/dashboard_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/replay_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/sim_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/camera_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/perception_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD)/bin/recorder_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	taskset -c 1 $(BUILD)/bin/landing_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD)

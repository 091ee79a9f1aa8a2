# Two entry points (see README): `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# `make test-sanitize`: AddressSanitizer + UndefinedBehaviorSanitizer build of the whole suite.
ASAN_BUILD_DIR ?= build-asan
# GCC 12 reports false -Wmaybe-uninitialized in libstdc++'s <regex> under the sanitizers at -O1.
SANITIZE_FLAGS ?= -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all \
  -Wno-maybe-uninitialized
# `make test` also builds the estimator's tests (SANITIZE_MODULES) with ASan + UBSan
# in SANITIZE_CORE_DIR and runs them: every submission is checked, not only nightly.
SANITIZE_CORE_DIR ?= build-asan-core
SANITIZE_MODULES ?= geometry;imu;filter
SANITIZE_TARGETS ?= test_geometry test_imu test_filter
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan-suppressions.txt:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# `make fuzz`: libFuzzer targets (clang), each run for FUZZ_RUNS executions or
# FUZZ_SECONDS seconds, whichever ends first (0 = no limit), from fuzz/seeds/.
FUZZ_BUILD_DIR ?= build-fuzz
FUZZ_RUNS ?= 100000
FUZZ_SECONDS ?= 30

.PHONY: deps configure build demo test test-all test-sanitize test-sanitize-estimator fuzz bench clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# Only the app and the modules it links, not the test suite: the same build
# tree as `make test`, which builds the rest.
demo: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target fcvio
	./$(BUILD_DIR)/apps/fcvio demo --out fcvio-demo

# The CI suite: everything except the `slow` label, then the estimator's
# tests under the sanitizers.
test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -LE slow
	@$(MAKE) --no-print-directory test-sanitize-estimator

# The estimator's tests (geometry, IMU, filter) built with ASan + UBSan, every
# report fatal; part of `make test`.
test-sanitize-estimator: deps
	@cmake -S . -B $(SANITIZE_CORE_DIR) -DCMAKE_BUILD_TYPE=Sanitize -DFCVIO_TEST_TIMEOUT_SCALE=10 \
	  -DFCVIO_TEST_MODULES="$(SANITIZE_MODULES)" \
	  -DCMAKE_CXX_FLAGS_SANITIZE="$(SANITIZE_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
	  $(CMAKE_FLAGS) > /dev/null
	@cmake --build $(SANITIZE_CORE_DIR) -j $(JOBS) --target $(SANITIZE_TARGETS)
	cd $(SANITIZE_CORE_DIR) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS) -LE slow

# Everything, including slow statistical tests.
test-all: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# The CI suite (everything except `slow`) built with ASan + UBSan: any
# sanitizer report fails its test (halt_on_error, no recovery). fontconfig's
# process-lifetime caches are suppressed (scripts/lsan-suppressions.txt).
test-sanitize: deps
	@cmake -S . -B $(ASAN_BUILD_DIR) -DCMAKE_BUILD_TYPE=Sanitize -DFCVIO_TEST_TIMEOUT_SCALE=10 \
	  -DCMAKE_CXX_FLAGS_SANITIZE="$(SANITIZE_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
	  $(CMAKE_FLAGS) > /dev/null
	@cmake --build $(ASAN_BUILD_DIR) -j $(JOBS)
	cd $(ASAN_BUILD_DIR) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS) -LE slow

# Builds the libFuzzer targets with clang and runs each (see fuzz/README.md).
fuzz:
	@bash scripts/install-deps.sh fuzz
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD_DIR) -DFCVIO_FUZZ=ON -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > /dev/null
	@cmake --build $(FUZZ_BUILD_DIR) -j $(JOBS) --target fuzz_all
	bash fuzz/run_fuzzers.sh $(FUZZ_BUILD_DIR)/fuzz $(FUZZ_RUNS) $(FUZZ_SECONDS)

bench: build
	./$(BUILD_DIR)/bench/bench_update --benchmark_min_time=0.5

clean:
	rm -rf $(BUILD_DIR)

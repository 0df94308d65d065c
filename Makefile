# Quick start:  make run   |   make test
BUILD ?= build
JOBS  ?= $(shell nproc)
OUT   ?= results/kitchen

.PHONY: setup configure build build-cli run test test-asan fuzz format-check clean

setup:
	@bash scripts/setup.sh

configure: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null

# Everything: libraries, the CLI, the test executables and the benchmark target.
build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Only the `articover` command line, the Python module (build/python) and the libraries they
# link: what `make run` needs, without the test executables.
build-cli: configure
	@cmake --build $(BUILD) -j $(JOBS) --target articover_run_targets

run: build-cli
	@bash scripts/run_default.sh $(BUILD) $(OUT)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The test suite built with ASan + UBSan (docs/reliability.md). ASAN_TEST_ARGS / ASAN_TEST_REGEX
# narrow ctest (e.g. ASAN_TEST_ARGS="-L cpu", ASAN_TEST_REGEX='^Resume\.').
ASAN_BUILD ?= build-asan
ASAN_TEST_ARGS ?=
ASAN_TEST_REGEX ?=
SAN_FLAGS = -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
            -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DARTICOVER_BUILD_BENCHMARKS=OFF
test-asan: setup
	@cmake -S . -B $(ASAN_BUILD) $(SAN_FLAGS) -DARTICOVER_SANITIZE=address,undefined >/dev/null
	@. scripts/sanitizer_env.sh && cmake --build $(ASAN_BUILD) -j $(JOBS)
	@. scripts/sanitizer_env.sh && cd $(ASAN_BUILD) && ctest --output-on-failure -j $(JOBS) $(ASAN_TEST_ARGS) \
	  $(if $(ASAN_TEST_REGEX),-R '$(ASAN_TEST_REGEX)')

# libFuzzer targets (clang, ASan + UBSan) run FUZZ_SECONDS each (tests/fuzz/README.md).
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 20
fuzz: setup
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) $(SAN_FLAGS) -DARTICOVER_FUZZ=ON \
	  -DARTICOVER_SANITIZE=address,undefined >/dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_targets
	@bash scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

format-check:
	@bash scripts/check_format.sh

clean:
	rm -rf $(BUILD)

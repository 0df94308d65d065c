# Quick start:  make run   |   make test
BUILD ?= build
JOBS  ?= $(shell nproc)
OUT   ?= results/kitchen

.PHONY: setup configure build build-cli run test test-asan fuzz format-check clean

setup:
	@bash scripts/setup.sh

# Ninja for a new build folder: it compiles a target's sources while the libraries it links are
# still being built, where Make waits for each library, so a fresh build keeps both cores busy.
# A folder configured before keeps its generator (CMake refuses to switch).
GENERATOR = $(shell sed -n 's/^CMAKE_GENERATOR:INTERNAL=//p' $(BUILD)/CMakeCache.txt 2>/dev/null)

configure: setup
	@cmake -S . -B $(BUILD) -G "$(or $(GENERATOR),Ninja)" -DCMAKE_BUILD_TYPE=Release >/dev/null

# Everything: libraries, the CLI, the test executables and the benchmark target.
build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Only the `articover` command line and the libraries it links: what `make run` needs first.
build-cli: configure
	@cmake --build $(BUILD) -j $(JOBS) --target articover

# The kitchen job first, then the Python module (build/python) for the Python quick start: the
# first result does not wait for the module's compile.
run: build-cli
	@bash scripts/run_default.sh $(BUILD) $(OUT)
	@echo "make run: building the Python module (build/python) for the Python examples"
	@cmake --build $(BUILD) -j $(JOBS) --target articover_run_targets >/dev/null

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

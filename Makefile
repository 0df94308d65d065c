# Quick start:  make run   |   make test
BUILD ?= build
JOBS  ?= $(shell nproc)
OUT   ?= results/kitchen

.PHONY: setup configure build run test format-check clean

setup:
	@bash scripts/setup.sh

configure: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

run: build
	@bash scripts/run_default.sh $(BUILD) $(OUT)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

format-check:
	@bash scripts/check_format.sh

clean:
	rm -rf $(BUILD)

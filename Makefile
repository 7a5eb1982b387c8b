# munes: thin wrapper around CMake. `make demo` and `make test` are all a
# newcomer needs; both install missing Debian packages first.
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: all build setup test demo bench format clean

all: build

setup:
	@bash scripts/setup

build: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

demo: build
	@$(BUILD)/bin/munes demo

bench: build
	@$(BUILD)/bin/bench_simulate

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	@rm -rf $(BUILD)

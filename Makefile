# munes: thin wrapper around CMake. `make demo` and `make test` are all a
# newcomer needs; both install missing Debian packages first.
BUILD ?= build
JOBS ?= $(shell nproc)

FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60

.PHONY: all build setup test demo bench fuzz format clean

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

# libFuzzer with ASan and UBSan (clang-14): each target of fuzz/ for
# FUZZ_SECONDS, findings kept in fuzz/findings/.
fuzz: build
	@CC=clang-14 CXX=clang++-14 cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DMUNES_FUZZ=ON -DMUNES_BUILD_TESTS=OFF -DMUNES_BUILD_BENCH=OFF \
	  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target fuzz_bag fuzz_ros_messages fuzz_files fuzz_yaml
	@bash scripts/fuzz $(FUZZ_BUILD) $(FUZZ_SECONDS) $(BUILD)/bin/munes

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	@rm -rf $(BUILD)

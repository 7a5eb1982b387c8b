# munes: thin wrapper around CMake. `make demo` and `make test` are all a
# newcomer needs; both install missing Debian packages first.
BUILD ?= build
JOBS ?= $(shell nproc)

FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60

ASAN_BUILD ?= build-asan
# ASAN_QUICK=1 leaves out the end-to-end runs (a building simulated and
# mapped over minutes, the demo, the report in Chromium), which take four to
# eight times as long instrumented; CI runs them all.
ASAN_LONG := ^(Demo|Report|Mapper|MapVoxelizer|FlightEnds|TransitionKinds|LidarFaults)\.|^MapCli\.(PlansOn|LoopsAre|TheResultBag|WritesEvery|AnInterrupted|TheBagPath)
ASAN_EXCLUDE := $(if $(ASAN_QUICK),-E '$(ASAN_LONG)',)
# Seconds a test may take instrumented (the demo takes about 4.5 min).
ASAN_TEST_TIMEOUT ?= 1800

.PHONY: all build setup test asan demo bench fuzz format clean

all: build

setup:
	@bash scripts/setup

build: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The suite built with AddressSanitizer and UndefinedBehaviorSanitizer (gcc):
# any report fails the test that caused it.
asan: setup
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
	  -DMUNES_BUILD_BENCH=OFF -DMUNES_TEST_TIMEOUT=$(ASAN_TEST_TIMEOUT) -DMUNES_ASAN_ICP_WITHOUT_SCOPE_CHECK=ON \
	  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null
	@cmake --build $(ASAN_BUILD) -j$(JOBS)
	@cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j$(JOBS) $(ASAN_EXCLUDE)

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
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target fuzz_bag fuzz_mcap fuzz_sqlite fuzz_ros_messages fuzz_files fuzz_yaml fuzz_map_folder
	@bash scripts/fuzz $(FUZZ_BUILD) $(FUZZ_SECONDS) $(BUILD)/bin/munes

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	@rm -rf $(BUILD)

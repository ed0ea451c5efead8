# maintbot — the two set-up commands are `make run` and `make test` (README.md).
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
MAINTBOT := $(BUILD_DIR)/maintbot/cli/maintbot
RUN_OUT ?= out
RUN_ARGS ?= all --trials 3 --profile fast --out $(RUN_OUT)
SCENARIOS := peg_in_hole panel cooling_lubricant valve

.PHONY: all deps configure build test run bench fuzz format lint clean

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS) --timeout 900

# The main job: validate, plan and decompose the four scenarios, then the campaign in the cell (scripts/run-main).
run: build
	@scripts/run-main $(MAINTBOT) $(RUN_OUT) $(SCENARIOS)

bench: build
	@scripts/run-benchmarks $(BUILD_DIR)

# libFuzzer (clang, ASan + UBSan) on the assembly, scenario, URDF, mesh and STEP readers;
# docs/fuzzing.md.
FUZZ_SECONDS ?= 600
FUZZ_SCENARIO_SECONDS ?= 120
FUZZ_URDF_SECONDS ?= 60
FUZZ_MESH_SECONDS ?= 60
FUZZ_STEP_SECONDS ?= 60

fuzz:
	@scripts/run-fuzz $(FUZZ_SECONDS) $(FUZZ_SCENARIO_SECONDS) $(FUZZ_URDF_SECONDS) $(FUZZ_MESH_SECONDS) \
	  $(FUZZ_STEP_SECONDS)

format:
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

lint: configure
	@git ls-files 'maintbot/*.cpp' | xargs clang-tidy -p $(BUILD_DIR) --quiet

clean:
	@rm -rf $(BUILD_DIR)

# hydroarc: the two commands of the README, plus the pieces they are made of.
#   make run   - install missing Debian packages, build (Release), run the paper scenario
#   make test  - the same set-up, then the whole test suite (CTest)
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
# Debian's interpreter: the one python3-matplotlib, numpy and pybind11 are built for.
PYTHON ?= /usr/bin/python3
CONFIG ?= configs/paper.toml
OUT ?= results/paper

.PHONY: all deps configure build run test bench format clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DPython3_EXECUTABLE=$(PYTHON)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	$(BUILD_DIR)/hydroarc run $(CONFIG) --out $(OUT)
	PYTHONPATH=python $(PYTHON) -m hydroarc.plot $(OUT)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/hydroarc_bench

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp' '*.h')

clean:
	rm -rf $(BUILD_DIR)

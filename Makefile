# hydroarc: the two commands of the README, plus the pieces they are made of.
#   make run   - install missing Debian packages, build (Release), run the paper scenario
#   make test  - the same set-up, then the whole test suite (CTest)
#   make compare - every controller on the suite -> results/compare, with its figures
#   make tune    - re-tune every controller on every configs/tuning/<profile>.toml -> configs/tuned/<profile>/
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
# Debian's interpreter: the one python3-matplotlib, numpy and pybind11 are built for.
PYTHON ?= /usr/bin/python3
CONFIG ?= configs/paper.toml
OUT ?= results/paper
COMPARE_OUT ?= results/compare
TUNED_OUT ?= configs/tuned

.PHONY: all deps configure build compare tune run test bench sanitize fuzz format clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DPython3_EXECUTABLE=$(PYTHON)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target all all_verify_interface_header_sets

compare: build
	$(BUILD_DIR)/hydroarc compare --out $(COMPARE_OUT)
	$(BUILD_DIR)/hydroarc plot $(COMPARE_OUT)

tune: build
	$(BUILD_DIR)/hydroarc tune --out $(TUNED_OUT)

run: build
	$(BUILD_DIR)/hydroarc run $(CONFIG) --out $(OUT)
	$(BUILD_DIR)/hydroarc plot $(OUT)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/hydroarc_bench

# The whole C++ test suite under AddressSanitizer + UndefinedBehaviorSanitizer.
SAN_FLAGS = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPython3_EXECUTABLE=$(PYTHON) \
	  -DCMAKE_C_FLAGS="$(SAN_FLAGS)" -DCMAKE_CXX_FLAGS="$(SAN_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="$(SAN_FLAGS)" -DCMAKE_SHARED_LINKER_FLAGS="$(SAN_FLAGS)" \
	  -DHYDROARC_BUILD_PYTHON=OFF -DHYDROARC_BUILD_OCTAVE=OFF -DHYDROARC_BUILD_BENCH=OFF
	cmake --build build-asan -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir build-asan --output-on-failure -j $(JOBS) -LE 'long|mpi'

# libFuzzer campaigns on the scenario loader, the --set parser and the campaign spec
# loader (clang-14).
# FUZZ_SECONDS per target; the seed corpus in fuzz/corpus is read, never written.
FUZZ_SECONDS ?= 30
FUZZ_FLAGS = -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
fuzz: deps
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPython3_EXECUTABLE=$(PYTHON) \
	  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DCMAKE_C_FLAGS="$(FUZZ_FLAGS)" -DCMAKE_CXX_FLAGS="$(FUZZ_FLAGS)" \
	  -DHYDROARC_FUZZ=ON -DHYDROARC_BUILD_TESTS=OFF -DHYDROARC_BUILD_BENCH=OFF \
	  -DHYDROARC_BUILD_PYTHON=OFF -DHYDROARC_BUILD_OCTAVE=OFF -DHYDROARC_WARNINGS_AS_ERRORS=OFF
	cmake --build build-fuzz -j $(JOBS) --target fuzz_config fuzz_set fuzz_campaign
	for t in config set campaign; do \
	  mkdir -p build-fuzz/corpus/$$t && \
	  build-fuzz/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -max_len=4096 \
	    -print_final_stats=1 build-fuzz/corpus/$$t fuzz/corpus/$$t || exit 1; \
	done

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp' '*.h')

clean:
	rm -rf $(BUILD_DIR)

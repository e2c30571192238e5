# hrlq: thin wrapper over CMake. `make deps && make && make test`.
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
# Extra CMake options, e.g. `make CMAKE_ARGS=-DHRLQ_WERROR=ON` (what CI does);
# given on an existing build folder, they are applied to it.
CMAKE_ARGS ?=

DEB_PACKAGES := build-essential cmake pkg-config git \
  libbullet-dev libbullet-extras-dev libeigen3-dev liburdfdom-dev libtinyxml2-dev \
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev libspdlog-dev \
  libgtest-dev libgmock-dev libbenchmark-dev libopenmpi-dev openmpi-bin \
  libosmesa6-dev libopencv-dev libceres-dev libplplot-dev plplot-driver-cairo \
  gnuplot-nox fonts-dejavu-core libprotobuf-dev protobuf-compiler \
  clang libclang-rt-dev libomp-dev

.PHONY: all build deps test test-fast bench clean run format figures sanitize tsan fuzz

all: build

# ccache, where installed, makes rebuilds across branches and clean clones cheap.
CCACHE := $(shell command -v ccache 2>/dev/null)

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE)) $(CMAKE_ARGS)

build: $(BUILD_DIR)/CMakeCache.txt
	$(if $(strip $(CMAKE_ARGS)),cmake -S . -B $(BUILD_DIR) $(CMAKE_ARGS))
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Idempotent: installs only what is missing; runs apt-get update only then.
deps:
	@missing=$$(for p in $(DEB_PACKAGES); do \
	    dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  SUDO=$$( [ $$(id -u) -eq 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "all $(words $(DEB_PACKAGES)) packages present"; fi

test: build
	cd $(BUILD_DIR) && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
	  ctest --output-on-failure -j $(JOBS) --timeout 900

# The main job on its built-in defaults.
run: build
	$(BUILD_DIR)/hrl sim --gait sine --path paths/path1.yaml --out results/sim_sine_path1.csv

# The reference figures of analysis/README.md, from the committed artefacts
# under results/reference/ (no training). The latent sweep over 5 seeds takes
# a few CPU-minutes; its outputs go to results/figures_sweep/ (not committed).
REF := results/reference/figures
P1 := $(REF)/latent_path1/N16_b4_lr0.015_nu0.03_k4
P2 := $(REF)/latent_path2/N16_b4_lr0.015_nu0.03_k4
EX := $(REF)/expert_pretrain/N8_b4_lr0.015_nu0.03
HRL := $(BUILD_DIR)/hrl
figures: build
	$(HRL) policy init --method latent --out results/zero_latent.json
	$(HRL) figure path --legend none --panel paths/path1.yaml=results/zero_latent.json --panel paths/path2.yaml=results/zero_latent.json \
	  --panel paths/path3.yaml=results/zero_latent.json --label "zero policy" --label "zero policy" --label "zero policy" \
	  --title "paths 1, 2, 3 (dark: allowed region; green: goal; orange: the zero policy's default trot, straight ahead until it leaves)" \
	  --width 1500 --height 520 --out analysis/doc/paths.png
	$(HRL) figure path --panel paths/bend_left.yaml=$(P1)/seed1/policy.json,$(P1)/seed2/policy.json,$(P1)/seed3/policy.json,$(P1)/seed4/policy.json,$(P1)/seed5/policy.json \
	  --title "latent hierarchy (k = 4) on path 1, 5 seeds" --width 760 --height 520 --out analysis/doc/path1_latent_seeds.png
	$(HRL) figure path --legend outside --panel paths/bend_left.yaml=$(P1)/seed1/policy.json,$(P1)/seed2/policy.json \
	  --panel paths/s_right_left.yaml=$(P2)/seed1/policy.json,$(P2)/seed2/policy.json \
	  --label seed1 --label seed2 --label "seed1 (low level: path 1 seed1)" --label "seed2 (low level: path 1 seed2)" \
	  --title "both paths, one low level per seed (path 2: new high level, frozen low level)" \
	  --width 1400 --height 440 --out analysis/doc/paths_shared_low_level.png
	$(HRL) figure curves --results results/reference/paper --paths-dir results/reference/paper/paths \
	  --title "Learning curves, bench/experiments/paper.yaml, first-design paths (mean over 5 seeds, band: standard error)" --out analysis/doc/learning_curves.png
	$(HRL) figure timeline --path paths/bend_left.yaml --item $(P1)/seed2/policy.json --item $(P1)/seed1/policy.json \
	  --item $(P1)/seed3/policy.json --item $(P1)/seed4/policy.json --item $(P1)/seed5/policy.json \
	  --csv $(REF)/claim4_latent_path1.csv --out analysis/doc/timeline_latent_path1_seed2.png
	$(HRL) figure expert --policy $(EX)/seed1/policy.json --results results/reference/paper \
	  --title "expert baseline: steering low level (seed 1) and its pre-training" --out analysis/doc/expert.png
	$(HRL) render --replay $(P1)/seed2/policy.json --path paths/bend_left.yaml --out results/render_seed2 --composite 6
	$(HRL) latent sweep --runs $(REF)/latent_path1 --out results/figures_sweep --grid 7 --starts 2 --samples 16 --threads $(JOBS)
	$(HRL) latent sweep --runs $(REF)/latent2_path1 --out results/figures_sweep_k2 --grid 9 --starts 2 --threads $(JOBS)
	cp results/figures_sweep_k2/seed1/sweep_slice.png analysis/doc/latent_sweep_square_k2_seed1.png

bench: build
	@for b in $(BUILD_DIR)/bench_*; do [ -x $$b ] && echo "== $$b" && $$b; done

format:
	clang-format -i $$(git ls-files '*.cc' '*.h')

# ---------------------------------------------------------------------------
# Reliability builds (tests/README.md), each in its own folder so the normal
# build is untouched; not run by CI (they take longer than its 20 minutes).
# Run them niced on a shared machine: `nice -n 15 make sanitize JOBS=1`.
# ---------------------------------------------------------------------------
SAN_COMMON := -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE))
ASAN_FLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
TSAN_FLAGS := -fsanitize=thread -fno-omit-frame-pointer
CTEST_ENV := OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
SAN_SUPP := $(CURDIR)/tests/sanitizers

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer (gcc).
sanitize:
	cmake -S . -B build-asan $(SAN_COMMON) -DCMAKE_CXX_FLAGS="$(ASAN_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="$(ASAN_FLAGS)" $(CMAKE_ARGS)
	cmake --build build-asan -j $(JOBS)
	cd build-asan && $(CTEST_ENV) \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1 \
	  LSAN_OPTIONS=suppressions=$(SAN_SUPP)/lsan.supp:print_suppressions=0 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS) --timeout 1800 $(CTEST_ARGS)

# The threaded tests under ThreadSanitizer. With clang and LLVM's OpenMP
# runtime (libomp, in clang's packages) and its Archer tool, which tells TSan
# what OpenMP's barriers and task ends synchronise: GCC's libgomp is not
# instrumented, and TSan reports every parallel loop over it as a race.
# TSAN_TESTS (default: tests/sanitizers/tsan_tests.txt) selects the tests.
ARCHER := $(firstword $(wildcard $(dir $(realpath $(shell command -v clang++ 2>/dev/null)))../lib/libarcher.so))
TSAN_TESTS ?= $(shell grep -v '^\#' tests/sanitizers/tsan_tests.txt 2>/dev/null | paste -sd'|')
tsan:
	@test -n "$(ARCHER)" || { echo "make tsan: no libarcher.so beside clang++ (make deps)"; exit 1; }
	cmake -S . -B build-tsan $(SAN_COMMON) -DCMAKE_CXX_COMPILER=clang++ -DHRLQ_WITH_MPI=OFF \
	  -DCMAKE_CXX_FLAGS="$(TSAN_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(TSAN_FLAGS)" $(CMAKE_ARGS)
	cmake --build build-tsan -j $(JOBS)
	cd build-tsan && $(CTEST_ENV) OMP_TOOL_LIBRARIES=$(ARCHER) \
	  TSAN_OPTIONS=ignore_noninstrumented_modules=1:halt_on_error=1:second_deadlock_stack=1:suppressions=$(SAN_SUPP)/tsan.supp \
	  ctest --output-on-failure -j $(JOBS) --timeout 1800 -R '$(TSAN_TESTS)' $(CTEST_ARGS)

# libFuzzer targets of tests/fuzz/ (clang), each run FUZZ_SECONDS on its corpus.
FUZZ_SECONDS ?= 60
fuzz:
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_COMPILER=clang++ -DHRLQ_FUZZ=ON -DHRLQ_WITH_MPI=OFF \
	  $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE)) $(CMAKE_ARGS)
	cmake --build build-fuzz -j $(JOBS) --target hrlq_fuzz
	tests/fuzz/run_all.sh build-fuzz $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD_DIR)

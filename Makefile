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
  clang libclang-rt-dev libomp-dev clang-format \
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib

.PHONY: all build deps test test-fast bench clean run format format-check figures sanitize tsan fuzz reproduce-all pipeline compare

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

# ---------------------------------------------------------------------------
# make reproduce-all [SCALE=smoke|quick|paper] [MPI_RANKS=N] [THREADS=T]
# Every result from one command (README.md, "Reproducing the results"). Each
# stage is a target of its own under results/<scale>/.pipeline/ whose
# prerequisites are its inputs (the experiment file, the path files, the built
# hrl, the outputs of earlier stages): an interrupted run picks up where it
# stopped (hrl batch resumes its runs itself), and a changed input reruns only
# what depends on it. The training's stamp (train.sum) is rewritten only when
# its outputs change, so rerunning a finished batch reruns nothing after it.
# ---------------------------------------------------------------------------
SCALE ?= quick
EXPERIMENT_smoke := bench/experiments/smoke_all.yaml
EXPERIMENT_quick := bench/experiments/quick.yaml
EXPERIMENT_paper := bench/experiments/paper.yaml
EXPERIMENT := $(EXPERIMENT_$(SCALE))
ifneq ($(filter reproduce-all pipeline compare,$(MAKECMDGOALS)),)
ifeq ($(EXPERIMENT),)
$(error SCALE must be smoke, quick or paper, got '$(SCALE)')
endif
endif
OUT := results/$(SCALE)
ST := $(OUT)/.pipeline
# Episodes in parallel per process; under MPI, one thread per rank by default.
THREADS ?= $(if $(MPI_RANKS),1,$(JOBS))
# The path of claim 1 (hrl compare --train-path); claim 2 is on the others.
CLAIM_PATH ?= path1
MPIRUN ?= mpirun
MPIRUN_FLAGS ?=
BATCH_LAUNCH := $(if $(MPI_RANKS),$(MPIRUN) -np $(MPI_RANKS) $(MPIRUN_FLAGS))
# The path files the experiment trains on (its `path:` fields) and their names.
EXP_PATHS := $(if $(EXPERIMENT),$(sort $(shell sed -n 's/^[[:space:]]*path:[[:space:]]*\([^[:space:]#]*\).*/\1/p' $(EXPERIMENT))))
EXP_PATH_NAMES := $(basename $(notdir $(EXP_PATHS)))
# Sizes of the analysis stages per scale: smoke is a pipeline check in minutes;
# quick sweeps as the committed reference sweeps (`make figures`); paper uses
# the tools' own defaults (analysis/README.md).
SWEEP_ARGS_smoke := --grid 3 --starts 1 --samples 4 --steps 200
SWEEP_ARGS_quick := --grid 7 --starts 2 --samples 16
RENDER_ARGS_smoke := --fps 10 --width 320 --height 240
EXPERT_ARGS_smoke := --count 5 --steps 300
EXPERT_SWEEP_ARGS_smoke := --steps 200
SWEEP_ARGS := $(SWEEP_ARGS_$(SCALE))
RENDER_ARGS := $(RENDER_ARGS_$(SCALE))
EXPERT_ARGS := $(EXPERT_ARGS_$(SCALE))
EXPERT_SWEEP_ARGS := $(EXPERT_SWEEP_ARGS_$(SCALE))
REPLAY_SAMPLE := analysis/replay/samples/synthetic_run
REPLAY_INPUTS := $(wildcard $(REPLAY_SAMPLE)/*) paths/bend_left.yaml paths/path1.yaml
# Real versus sim on path 1 (stage 6): the emulated run's length, the fit and
# held-out windows of hrl sysid and its iterations, simulated runs per
# simulation. Smoke: a pipeline check in seconds.
HARDWARE_ARGS_smoke := --time-limit 2
SYSID_ARGS_smoke := --fit-end 0.6 --test-end 1.2 --iterations 1
HW_REPLAY_ARGS_smoke := --sim-runs 2
HARDWARE_ARGS_quick := --time-limit 20
SYSID_ARGS_quick := --fit-end 1.5 --test-end 3 --iterations 6
HW_REPLAY_ARGS_quick := --sim-runs 8
HARDWARE_ARGS := $(or $(HARDWARE_ARGS_$(SCALE)),--time-limit 20)
SYSID_ARGS := $(or $(SYSID_ARGS_$(SCALE)),--fit-end 1.5 --test-end 3 --iterations 6)
HW_REPLAY_ARGS := $(or $(HW_REPLAY_ARGS_$(SCALE)),--sim-runs 8)

PIPE := bench/pipeline/pipeline.sh
PIPE_STAGES := train curves sweeps figures render replay compare index
# The pipeline's start, once (a sub-make gets it on its command line).
ifndef PIPELINE_T0
PIPELINE_T0 := $(shell date +%s)
endif
export PIPELINE_T0
export PIPELINE_SCALE := $(SCALE)
export PIPELINE_STAGES := $(PIPE_STAGES)
export PIPELINE_HRL := $(HRL)
N_STAGES := $(words $(PIPE_STAGES))
stage_k = $(words $(wordlist 1,$(shell echo $(PIPE_STAGES) | tr ' ' '\n' | grep -nx $(1) | cut -d: -f1),$(PIPE_STAGES)))
BEGIN = @$(PIPE) begin $(ST) $(call stage_k,$(1)) $(N_STAGES) $(1)
END = @$(PIPE) end $(ST) $(call stage_k,$(1)) $(N_STAGES) $(1) && touch $@
RUN = $(PIPE) run $(ST)

# Build first (its own make), then the stages against the built hrl's date.
reproduce-all:
	@case "$(MPI_RANKS)" in "") ;; *[!0-9]*|0*) echo "make reproduce-all: MPI_RANKS must be a positive integer, got '$(MPI_RANKS)'"; exit 2;; esac
	@case "$(THREADS)" in *[!0-9]*|0*|"") echo "make reproduce-all: THREADS must be a positive integer, got '$(THREADS)'"; exit 2;; esac
	@$(MAKE) --no-print-directory build
	@$(MAKE) --no-print-directory pipeline SCALE=$(SCALE) PIPELINE_T0=$(PIPELINE_T0)
	@$(PIPE) report $(ST) $(PIPELINE_T0)
	@if [ "$$(cat $(ST)/compare.status 2>/dev/null)" = 1 ]; then \
	  echo "WARNING: a claim that held in $(REFERENCE) no longer holds: $(OUT)/compare.txt"; fi
	@echo "index: $(OUT)/README.md"

pipeline: $(ST)/index.done

# 1. Training of every stage of the experiment, its selections, learning-curve
#    CSVs and summary tables (hrl batch; it skips finished runs and resumes
#    interrupted ones), and the claims' verdicts with their numbers.
$(ST)/train.done: $(EXPERIMENT) $(EXP_PATHS) $(HRL) $(PIPE)
	$(call BEGIN,train)
	@$(RUN) train $(BATCH_LAUNCH) $(HRL) batch $(EXPERIMENT) --results $(OUT) --threads $(THREADS) --quiet
	@$(RUN) train $(HRL) compare $(OUT) --train-path $(CLAIM_PATH) --out $(OUT)/claims.txt
	@$(PIPE) stamp $(ST) $(OUT)
	$(call END,train)
$(ST)/train.sum: $(ST)/train.done ;

# 2. Learning-curve figure of the paths (the CSVs and tables come from stage 1).
$(ST)/curves.done: $(ST)/train.sum $(EXP_PATHS) $(HRL)
	$(call BEGIN,curves)
	@mkdir -p $(OUT)/curves
	@$(RUN) curves $(HRL) figure curves --results $(OUT) $(foreach p,$(EXP_PATH_NAMES),--group $(p)) \
	  --title "Learning curves, $(EXPERIMENT) (mean over seeds, band: standard error)" --out $(OUT)/curves/learning_curves.png
	@$(RUN) curves $(HRL) figure curves --results $(OUT) --group expert_pretrain \
	  --title "Expert pre-training, $(EXPERIMENT)" --width 640 --out $(OUT)/curves/expert_pretrain.png
	$(call END,curves)

# 3. Latent-space sweeps: latent_path1's selected setting and its 2-D latent
#    setting when it was run and not selected; the expert's pre-trained low
#    levels over 21 steering inputs; then the route test (`hrl path check
#    --sweep`): over each seed's steady commands, can any high level follow
#    each path of the experiment, and how fast (sweeps/routes.md; and
#    sweeps/routes.csv, one row per low level and path, `hrl path check --csv`).
$(ST)/sweeps.done: $(ST)/train.sum $(EXP_PATHS) $(HRL) $(PIPE)
	$(call BEGIN,sweeps)
	@set -e; W=$$($(PIPE) winner $(OUT) latent_path1); K2=$$($(PIPE) setting $(OUT) latent_path1 _k2 2>/dev/null || true); \
	  $(RUN) sweeps $(HRL) latent sweep --runs $$W --out $(OUT)/sweeps/latent_path1_selected --label "latent_path1 $$(basename $$W)" \
	    $(SWEEP_ARGS) --threads $(THREADS); \
	  if [ -n "$$K2" ] && [ "$$K2" != "$$W" ]; then \
	    $(RUN) sweeps $(HRL) latent sweep --runs $$K2 --out $(OUT)/sweeps/latent_path1_k2 --label "latent_path1 $$(basename $$K2)" \
	      $(SWEEP_ARGS) --threads $(THREADS); \
	  else rm -rf $(OUT)/sweeps/latent_path1_k2; echo "latent_path1: no 2-D setting besides the selected one"; fi; \
	  EX=$$($(PIPE) winner $(OUT) expert_pretrain); \
	  $(RUN) sweeps $(HRL) latent sweep --runs $$EX --out $(OUT)/sweeps/expert_pretrain --label "expert_pretrain" \
	    --grid 21 --starts 1 $(EXPERT_SWEEP_ARGS) --threads $(THREADS); \
	  $(RUN) sweeps $(PIPE) routes $(OUT) $(HRL) $(EXP_PATHS)
	$(call END,sweeps)

# 4. Rollouts on the paths (every method; every latent seed), the high-level
#    timeline with claim 4's CSV, the expert's steering figure. The run
#    folders are looked up first (set -e: a missing stage stops the stage).
$(ST)/figures.done: $(ST)/train.sum $(EXP_PATHS) $(HRL)
	$(call BEGIN,figures)
	@mkdir -p $(OUT)/figures
	@set -e; $(foreach p,$(EXP_PATH_NAMES),$(foreach m,flat expert latent,$(m)_$(p)=$$($(PIPE) first $(OUT) $(m)_$(p)); )) \
	  $(RUN) figures $(HRL) figure path \
	  $(foreach p,$(EXP_PATH_NAMES),--panel paths/$(p).yaml=$$flat_$(p),$$expert_$(p),$$latent_$(p)) \
	  $(foreach p,$(EXP_PATH_NAMES),--label "flat $(p)" --label "expert $(p)" --label "latent $(p)") \
	  --title "every method on every path, first seed (its final evaluation episode)" --legend below --width 1500 --height 600 \
	  --out $(OUT)/figures/paths_methods.png
	@set -e; $(foreach p,$(EXP_PATH_NAMES),runs_$(p)=$$($(PIPE) runs $(OUT) latent_$(p)); ) \
	  $(RUN) figures $(HRL) figure path $(foreach p,$(EXP_PATH_NAMES),--panel paths/$(p).yaml=$$runs_$(p)) \
	  --title "latent hierarchy, every seed (final evaluation episode)" --legend below --width 1500 --height 600 \
	  --out $(OUT)/figures/paths_latent_seeds.png
	@set -e; items=$$($(PIPE) runs $(OUT) latent_path1 | tr ',' '\n' | sed 's/^/--item /'); \
	  $(RUN) figures $(HRL) figure timeline --path paths/path1.yaml $$items \
	  --csv $(OUT)/figures/claim4_latent_path1.csv --out $(OUT)/figures/timeline_latent_path1.png
	@set -e; ex=$$($(PIPE) first $(OUT) expert_pretrain); \
	  $(RUN) figures $(HRL) figure expert --policy $$ex/policy.json --results $(OUT) $(EXPERT_ARGS) \
	  --title "expert baseline: steering low level (first seed) and its pre-training" --out $(OUT)/figures/expert.png
	$(call END,figures)

# 5. 3-D render of latent_path1's first seed on path 1 (its final evaluation
#    episode): frames, video, composite still.
$(ST)/render.done: $(ST)/train.sum paths/path1.yaml $(HRL)
	$(call BEGIN,render)
	@set -e; run=$$($(PIPE) first $(OUT) latent_path1); \
	  $(RUN) render $(HRL) render --replay $$run --path paths/path1.yaml --out $(OUT)/render \
	  --video render.mp4 --composite 6 $(RENDER_ARGS)
	$(call END,render)

# 6. Real versus sim on a whole path, on SYNTHETIC hardware data
#    (analysis/replay/README.md): for the selected latent and expert
#    settings of path 1 (first seed), the policy on a perturbed robot
#    recorded as a robot log and a C3D capture (hrl emulate-hardware:
#    friction, strength, latency, body mass and centre, drops, dead
#    reckoning, clock and frame), the motor model identified from the log
#    (hrl sysid), and the replay against the nominal and the identified
#    simulation (hrl replay --identified-config); then the shipped sample.
$(ST)/replay.done: $(ST)/train.sum $(REPLAY_INPUTS) $(HRL)
	$(call BEGIN,replay)
	@rm -rf $(OUT)/replay
	@set -e; for m in latent expert; do \
	  run=$$($(PIPE) first $(OUT) $${m}_path1); d=$(OUT)/replay/$${m}_path1; mkdir -p $$d; \
	  $(RUN) replay $(HRL) emulate-hardware --policy $$run/policy.json --path paths/path1.yaml --out $$d/emulated \
	    --mocap-format c3d --seed 1 $(HARDWARE_ARGS); \
	  $(RUN) replay $(HRL) sysid --robot-log $$d/emulated/robot_log.pb --params strength,latency,friction $(SYSID_ARGS) \
	    --out $$d/sysid.yaml --sim-out $$d/identified_sim.yaml; \
	  $(RUN) replay $(HRL) replay --robot-log $$d/emulated/robot_log.pb --mocap $$d/emulated/mocap.c3d \
	    --layout $$d/emulated/layout.yaml --policy $$run/policy.json --path paths/path1.yaml \
	    --identified-config $$d/identified_sim.yaml $(HW_REPLAY_ARGS) --out $$d/comparison; \
	done
	@$(RUN) replay $(HRL) replay --replay-file $(REPLAY_SAMPLE)/replay.yaml --out $(OUT)/replay/sample
	$(call END,replay)

# 7. What changed against the reference results of the scale, when there are
#    any (REFERENCE, default results/reference/<scale>): hrl compare's report
#    in compare.txt. A lost claim does not stop the pipeline; it is reported
#    at the end and on the index page (make compare exits 1 for it).
REFERENCE ?= results/reference/$(SCALE)
REFERENCE_FILES := $(wildcard $(REFERENCE)/summary.csv $(REFERENCE)/ratios.csv $(REFERENCE)/curves_*.csv)
$(ST)/compare.done: $(ST)/train.sum $(REFERENCE_FILES) $(HRL)
	$(call BEGIN,compare)
	@if [ -f $(REFERENCE)/summary.csv ]; then \
	  $(RUN) compare $(HRL) compare $(OUT) $(REFERENCE) --train-path $(CLAIM_PATH) --out $(OUT)/compare.txt > /dev/null; \
	  rc=$$?; [ $$rc -le 1 ] || exit $$rc; echo $$rc > $(ST)/compare.status; tail -n 1 $(OUT)/compare.txt; \
	else echo "no reference results in $(REFERENCE)/ (summary.csv): nothing to compare"; rm -f $(OUT)/compare.txt $(ST)/compare.status; fi
	$(call END,compare)

# 8. The index page results/<scale>/README.md.
$(ST)/index.done: $(ST)/train.done $(ST)/curves.done $(ST)/sweeps.done $(ST)/figures.done $(ST)/render.done $(ST)/replay.done \
  $(ST)/compare.done $(PIPE)
	$(call BEGIN,index)
	@$(RUN) index $(PIPE) index $(OUT) $(SCALE) $(EXPERIMENT) $(ST)
	$(call END,index)

# hrl compare of a scale's results against a reference (default: the
# committed one, results/reference/<scale>); exit 1 when a claim that held in
# the reference no longer holds. CLAIM_PATH: the path of claim 1.
compare: build
	$(HRL) compare $(OUT) $(REFERENCE) --train-path $(CLAIM_PATH) --out $(OUT)/compare.txt

# Benchmarks are not part of `make` (tests do not need them): built here.
bench: build
	cmake --build $(BUILD_DIR) --target hrlq_benchmarks -j $(JOBS)
	@for b in $(BUILD_DIR)/bench_*; do [ -x $$b ] && echo "== $$b" && $$b; done

format:
	clang-format -i $$(git ls-files '*.cc' '*.h')

# Fails (naming the file and line) on any source that `make format` would change.
format-check:
	clang-format --dry-run --Werror $$(git ls-files '*.cc' '*.h')

# ---------------------------------------------------------------------------
# Reliability builds (tests/README.md), each in its own folder so the normal
# build is untouched; not run by CI (they take longer than its 20 minutes).
# Run them niced on a shared machine: `nice -n 15 make sanitize JOBS=1`.
# ---------------------------------------------------------------------------
# The Python module is left out: a sanitized extension needs the sanitizer's
# runtime loaded before the interpreter.
SAN_COMMON := -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DHRLQ_WITH_PYTHON=OFF \
  $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE))
# EIGEN_MALLOC_ALREADY_ALIGNED=1: under -fsanitize=address Eigen switches to its
# hand-made aligned allocator (malloc + 16 bytes, pointer shifted), while
# Debian's libceres.a, built without ASan, inlines Eigen's plain malloc/free.
# The linker keeps one copy of each Eigen template (an ODR clash that exists
# only in this build), so a matrix allocated by ours was freed by Ceres's:
# ASan's "bad-free" inside ceres::Covariance. glibc's and ASan's malloc both
# return 16-byte-aligned blocks on x86-64, what Eigen needs without AVX.
ASAN_FLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined \
  -DEIGEN_MALLOC_ALREADY_ALIGNED=1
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
	  -DCMAKE_CXX_COMPILER=clang++ -DHRLQ_FUZZ=ON -DHRLQ_WITH_MPI=OFF -DHRLQ_WITH_PYTHON=OFF \
	  $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE)) $(CMAKE_ARGS)
	cmake --build build-fuzz -j $(JOBS) --target hrlq_fuzz
	tests/fuzz/run_all.sh build-fuzz $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD_DIR)

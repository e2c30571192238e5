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
  gnuplot-nox fonts-dejavu-core libprotobuf-dev protobuf-compiler

.PHONY: all build deps test test-fast bench clean run format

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

bench: build
	@for b in $(BUILD_DIR)/bench_*; do [ -x $$b ] && echo "== $$b" && $$b; done

format:
	clang-format -i $$(git ls-files '*.cc' '*.h')

clean:
	rm -rf $(BUILD_DIR)

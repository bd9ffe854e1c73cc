# vanedem: `make figures` draws every figure of the paper, `make check` runs the tests and checks
# the paper's claims. Both install what a fresh Debian 12 machine lacks (tools/install-deps).
#
#   make / make engine   build build/bin/vanedem (Release, -O3)
#   make check           C++ tests (ctest) and Python tests and claim checks (pytest)
#   make check SANITIZE=1  the C++ tests built with AddressSanitizer + UBSan (in build-asan/)
#   make figures         every figure and figures/out/REPORT.md (see mk/figures.mk)
#   make figures ENGINE=lammps   the runs through LAMMPS, figures in figures/out/lammps (mk/lammps.mk)
#   make fuzz            the libFuzzer targets of the TOML and CSV readers, 60 s each (mk/fuzz.mk)
#   make clean           remove build products (not the runs: make clean-runs)

SHELL := /bin/bash
BUILD := build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
ifeq ($(SANITIZE),1)
  BUILD := build-asan
  CMAKE_FLAGS += -DVANEDEM_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
else
  CMAKE_FLAGS += -DCMAKE_BUILD_TYPE=Release
endif
VANEDEM := build/bin/vanedem
DEPS_STAMP := $(BUILD)/.deps-ok

.PHONY: all engine check check-cpp check-python deps clean clean-runs
all: engine
engine: $(VANEDEM)

# The packages are checked once per build directory; delete the stamp to check again.
$(DEPS_STAMP):
	@tools/install-deps
	@mkdir -p $(BUILD) && touch $@
deps: $(DEPS_STAMP)

$(BUILD)/CMakeCache.txt: CMakeLists.txt tests/cpp/CMakeLists.txt | $(DEPS_STAMP)
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS) > $(BUILD)/cmake.log && touch $@ || { cat $(BUILD)/cmake.log; exit 1; }

# The engine is rebuilt when one of its sources is newer than it, so that `make -n` tells the
# truth and the runs that depend on it are redone only when the engine changed. (The '+' lets
# cmake's build share make's job slots under make -jN; without -j it uses every core.)
ENGINE_SOURCES := $(wildcard engine/*.cpp engine/*.hpp engine/*.in engine/*.cmake) CMakeLists.txt
CMAKE_BUILD = +@set -o pipefail; cmake --build $(BUILD) $(if $(findstring -j,$(MAKEFLAGS)),,-j $(JOBS)) \
	$(1) | { grep -v -E "^\[ *[0-9]+%\]|Built target|Consolidate compiler|^g?make\[" || true; }
$(BUILD)/bin/vanedem: $(ENGINE_SOURCES) | $(BUILD)/CMakeCache.txt
	$(call CMAKE_BUILD,--target vanedem)
	@test -x $@

ifneq ($(BUILD),build)
$(VANEDEM): $(BUILD)/bin/vanedem
endif

# The Python interpreter with numpy, matplotlib, h5py and pytest (tools/find-python), looked for
# when a recipe first needs it and then kept. On a fresh machine there is none yet: the packages
# are installed then (tools/install-deps), before anything else; if that cannot be done, its
# command to run and one line of make's say so.
PY = $(eval PY := $(or $(shell tools/find-python 2>/dev/null),$(shell tools/install-deps >&2 && tools/find-python),\
  $(error no Python interpreter with numpy, matplotlib, h5py and pytest: install the packages \
  (tools/install-deps) and run make again)))$(PY)

check-cpp: $(BUILD)/bin/vanedem
	$(call CMAKE_BUILD)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

check-python: $(VANEDEM) | $(DEPS_STAMP)
	@py="$(PY)"; test -n "$$py" || exit 1; \
	  $$py -m pytest tests/python -q -p no:cacheprovider; rc=$$?; \
	  if [ $$rc -eq 5 ]; then echo "pytest: no tests collected"; rc=1; fi; exit $$rc

ifeq ($(SANITIZE),1)
check: check-cpp
else
# Both runners run and print their summaries; the check fails if either fails.
check: $(BUILD)/bin/vanedem
	@rc=0; $(MAKE) --no-print-directory check-cpp || rc=1; \
	  $(MAKE) --no-print-directory check-python || rc=1; \
	  if [ $$rc -ne 0 ]; then echo "make check: FAILED (see the summaries above)"; fi; exit $$rc
endif

clean:
	rm -rf build build-asan figures/out

clean-runs:
	rm -rf build/runs


-include mk/figures.mk
-include mk/fuzz.mk
-include mk/animation.mk
-include mk/spreader.mk
-include mk/lammps.mk

# The stored reference run of tests/python/test_reference_run.py, made again with this engine:
# only when a change of the physics is meant (say why in the commit; docs/architecture.md).
.PHONY: reference-run
reference-run: $(VANEDEM)
	$(VANEDEM) run tests/data/reference.toml -o tests/data/reference.h5 --quiet
	rm -f tests/data/reference.xmf

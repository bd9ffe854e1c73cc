# libFuzzer targets for the engine's input readers (fuzz/, docs/robustness.md). Included by the
# top Makefile (`-include mk/fuzz.mk`).
#
#   make fuzz                  build build-fuzz/ (clang, ASan + UBSan) and run each target 60 s
#   make fuzz FUZZ_SECONDS=600 ... for 10 minutes each
#   make fuzz-build            only build
#   make fuzz-toml / fuzz-csv  one target
#
# Each target fuzzes with its seeds (fuzz/corpus/<target>/, experiments/ for the TOML reader, and
# every input that once failed, fuzz/regressions/<target>/) and keeps what it finds in
# build-fuzz/corpus/<target>/. A crash, a hang (FUZZ_TIMEOUT s on one input), a leak or a
# sanitizer report stops it and fails the make; the input is written to build-fuzz/<target>-crash-*
# (or -timeout-, -leak-, -oom-): reproduce with `build-fuzz/fuzz_<target> FILE`, and add FILE to
# fuzz/regressions/<target>/ once the engine is fixed (tests/cpp/test_fuzz_regressions.cpp replays
# that folder in `make check`).

FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TIMEOUT ?= 10
FUZZ_TARGETS := toml csv
FUZZ_FLAGS ?=

.PHONY: fuzz fuzz-build $(FUZZ_TARGETS:%=fuzz-%)

fuzz: $(FUZZ_TARGETS:%=fuzz-%)

FUZZ_PACKAGES := clang-14 libclang-rt-14-dev
FUZZ_CXX = $(shell command -v clang++-14 || command -v clang++)
FUZZ_HAVE_LIBFUZZER = $(shell ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a 2>/dev/null | head -n 1)

# clang and libFuzzer from Debian: installed when missing (as root), else the command is printed.
$(FUZZ_BUILD)/CMakeCache.txt: fuzz/CMakeLists.txt | $(DEPS_STAMP)
	@if [ -z "$(FUZZ_CXX)" ] || [ -z "$(FUZZ_HAVE_LIBFUZZER)" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "make fuzz: installing $(FUZZ_PACKAGES)"; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -q $(FUZZ_PACKAGES) > /dev/null || \
	      { apt-get update -q > /dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q $(FUZZ_PACKAGES) > /dev/null; } || exit 1; \
	  else echo "make fuzz: needs clang and libFuzzer: sudo apt-get install $(FUZZ_PACKAGES)"; exit 1; fi; \
	fi
	@mkdir -p $(FUZZ_BUILD)
	cmake -S fuzz -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=$$(command -v clang++-14 || command -v clang++) \
	  > $(FUZZ_BUILD)/cmake.log || { cat $(FUZZ_BUILD)/cmake.log; exit 1; }

fuzz-build: $(FUZZ_BUILD)/CMakeCache.txt
	@set -o pipefail; cmake --build $(FUZZ_BUILD) -j $(JOBS) | { grep -v -E "^\[ *[0-9]+%\]|Built target|^g?make\[" || true; }

# One target; fuzz-toml seeds from experiments/ too.
fuzz_seeds_toml := experiments
$(FUZZ_TARGETS:%=fuzz-%): fuzz-%: fuzz-build
	@mkdir -p $(FUZZ_BUILD)/corpus/$* fuzz/regressions/$*
	@echo "fuzz_$*: $(FUZZ_SECONDS) s (log: $(FUZZ_BUILD)/fuzz_$*.log)"
	@scratch=$$(mktemp -d /dev/shm/vanedem-fuzz-$*-XXXXXX 2>/dev/null || mktemp -d); \
	VANEDEM_FUZZ_DIR=$$scratch UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
	  $(FUZZ_BUILD)/fuzz_$* -max_total_time=$(FUZZ_SECONDS) -timeout=$(FUZZ_TIMEOUT) -print_final_stats=1 \
	    -dict=fuzz/$*.dict -artifact_prefix=$(FUZZ_BUILD)/$*- $(FUZZ_FLAGS) \
	    $(FUZZ_BUILD)/corpus/$* fuzz/corpus/$* fuzz/regressions/$* $(fuzz_seeds_$*) \
	    > $(FUZZ_BUILD)/fuzz_$*.log 2>&1; \
	rc=$$?; rm -rf "$$scratch"; \
	if [ $$rc -ne 0 ]; then \
	  grep -E "ERROR|runtime error|^ +#[0-9]+ |SUMMARY|Test unit written|Base64" $(FUZZ_BUILD)/fuzz_$*.log \
	    | cut -c1-240 | head -n 40; \
	  echo "fuzz_$*: FAILED: the input is $$(ls -t $(FUZZ_BUILD)/$*-* 2>/dev/null | head -n 1)"; exit 1; \
	fi
	@grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" $(FUZZ_BUILD)/fuzz_$*.log | sed 's/^/  /'
	@echo "fuzz_$*: no crash, hang or sanitizer report in $(FUZZ_SECONDS) s"

# granrt — the two commands:
#   make demo   install missing Debian packages, build (Release), run the flagship case
#   make test   same set-up, then run every test with ctest, then the sanitizer and
#               fuzz checks (scripts/ci-sanitize.sh, scripts/ci-fuzz.sh; scope below)
#   make test-sanitize / make test-fuzz   the full-scope variants (docs/reliability.md)
BUILD ?= build
JOBS  ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release
export OMPI_ALLOW_RUN_AS_ROOT=1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1

.PHONY: all deps configure build demo test test-ctest test-sanitize test-fuzz bench clean

all: build

deps:
	@bash scripts/setup-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	@bash scripts/demo.sh $(BUILD)

# Scope of the sanitizer and fuzz checks inside `make test` (CI budget: see docs/reliability.md).
CI_SANITIZE_AREAS ?= common cli dem
CI_FUZZ_SECONDS ?= 60

test: test-ctest
	@SANITIZE_AREAS="$(CI_SANITIZE_AREAS)" JOBS=$(JOBS) bash scripts/ci-sanitize.sh
	@FUZZ_SECONDS=$(CI_FUZZ_SECONDS) JOBS=$(JOBS) bash scripts/ci-fuzz.sh

# The known-failing benchmarks run once, verbose, for their numbers: ctest passes them while the
# model misses their criteria (WILL_FAIL, or the driver's FAIL verdict) and fails them if one is met.
test-ctest: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE known-failing
	@echo "== known-failing benchmarks (the model misses their criteria; their numbers) =="
	@cd $(BUILD) && { ctest -L known-failing -V -j $(JOBS) > known-failing.log 2>&1; rc=$$?; \
	  grep -E "\[closure|\[restart|\[benchmark|Failure|actual|Test +#" known-failing.log; \
	  [ $$rc = 0 ] || { tail -n 60 known-failing.log; exit $$rc; }; }

# Full scope: every test area under ASan + UBSan (MPI/PETSc leaks suppressed), 5 min per fuzz harness.
test-sanitize: deps
	@SANITIZE_AREAS="common cli dem continuum calibration reliability" JOBS=$(JOBS) bash scripts/ci-sanitize.sh

test-fuzz: deps
	@FUZZ_SECONDS=300 JOBS=$(JOBS) bash scripts/ci-fuzz.sh

clean:
	rm -rf $(BUILD) $(BUILD).configure.log build-asan build-asan.configure.log build-fuzz build-fuzz.configure.log

# Set-up and everyday commands. `make run` and `make test` work on a fresh
# Debian 12 machine: they install what is missing, configure, build, then run.
BUILD ?= build
JOBS  ?= $(shell nproc)
SCENE ?=

.PHONY: run test build deps clean sanitize doc format

run: build
	$(BUILD)/pdfe $(SCENE)

# the whole suite, then the unit and fuzz tests again under the sanitizers
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	$(MAKE) sanitize

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

# The unit tests (GoogleTest) and the fuzz test under AddressSanitizer and
# UndefinedBehaviorSanitizer, in their own build folder. Leak detection is off:
# MPI_Init alone leaves 122 kB in 3,357 allocations of OpenMPI (libmpi and the
# components it loads) at exit, none of pdfe's. allocator_may_return_null: an enormous allocation throws
# std::bad_alloc as without ASan (pdfe reports it) instead of aborting. No
# suppressions: the unit tests are clean (OpenMPI replaces ASan's SIGSEGV
# handler, so a crash in uninstrumented deal.II shows as "Process received signal").
SANITIZE_BUILD ?= build-sanitize
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1:allocator_may_return_null=1:max_allocation_size_mb=8192:detect_stack_use_after_return=0 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" -DPDFE_SANITIZE=ON
	$(SANITIZE_ENV) cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS) -E '^(cli|library)\.'

# the API documentation (Doxygen): $(BUILD)/doc/html/index.html
doc: build
	cmake --build $(BUILD) --target doc

# the C++ layout of .clang-format, applied to every .h and .cc (ctest library.clang_format checks it)
format: deps
	tests/library/check_format.sh . clang-format -i

deps:
	scripts/install-dependencies

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD)

# Set-up and everyday commands. `make run` and `make test` work on a fresh
# Debian 12 machine: they install what is missing, configure, build, then run.
BUILD ?= build
JOBS  ?= $(shell nproc)
SCENE ?=

.PHONY: run test build deps clean

run: build
	$(BUILD)/pdfe $(SCENE)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

deps:
	scripts/install-dependencies

clean:
	rm -rf $(BUILD)

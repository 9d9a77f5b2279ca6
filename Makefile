# The two README commands. Everything else is CMake (see README.md).
#   make demo   install missing Debian packages, configure, build, run the demo
#   make test   the same set-up, then the whole regression through ctest
BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
MRCA := $(BUILD_DIR)/app/mrca

.PHONY: all deps configure build demo test clean

all: build

deps:
	@sh cmake/install-deps.sh
	@sh cmake/install-venv.sh $(BUILD_DIR)/venv

# The generator is chosen after deps, so a fresh machine gets Ninja too; an
# existing build directory keeps the generator it was made with.
configure: deps
	@if [ -f $(BUILD_DIR)/CMakeCache.txt ]; then \
	    cmake $(BUILD_DIR) >/dev/null; \
	else \
	    gen="Unix Makefiles"; command -v ninja >/dev/null 2>&1 && gen=Ninja; \
	    cmake -S . -B $(BUILD_DIR) -G "$$gen" -DCMAKE_BUILD_TYPE=Release -DMRCA_VENV_DIR=$(abspath $(BUILD_DIR))/venv; \
	fi

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The demo runs only the mrca binary: build that alone (about a third of the
# build's commands); `make test` builds the rest.
demo: configure
	@cmake --build $(BUILD_DIR) --target mrca -j $(JOBS)
	@sh regress/demo.sh $(MRCA)

test: build
	@ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD_DIR)

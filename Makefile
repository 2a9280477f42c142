# The two set-up commands of the README: `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= 2
OUT ?= out

.PHONY: all deps configure build test demo bench clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release > /dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

demo: build
	@mkdir -p $(OUT)
	$(BUILD_DIR)/trotlab leg-inertia --config examples/leg_inertia.yaml --out $(OUT)

bench: build
	$(BUILD_DIR)/bench/trotlab_bench

clean:
	rm -rf $(BUILD_DIR)

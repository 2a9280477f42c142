# The two set-up commands of the README: `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= 2
OUT ?= out

.PHONY: all deps configure build test demo bench tsan install docs clean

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

# ThreadSanitizer build of the tool and the suite (build-tsan/): runs the tests that run
# rollouts on several threads, and a parallel study, with TSAN failing on any data race.
TSAN_DIR ?= build-tsan
tsan: deps
	@cmake -S . -B $(TSAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTROTLAB_SANITIZE=thread > /dev/null
	@cmake --build $(TSAN_DIR) -j $(JOBS) --target trotlab trotlab_tests
	TSAN_OPTIONS="halt_on_error=1 exitcode=66" $(TSAN_DIR)/tests/trotlab_tests --gtest_filter='Parallel*:Batch*'
	TSAN_OPTIONS="halt_on_error=1 exitcode=66" $(TSAN_DIR)/trotlab study compensation --robot all --duration 1 --segment 1 --jobs 2 --out $(TSAN_DIR)/tsan_study

bench: build
	$(BUILD_DIR)/bench/trotlab_bench
	bench/sweep_scaling.sh $(BUILD_DIR)/trotlab

# The README's figures (docs/figures/): every study rerun with its shipped config;
# DOCS_SWEEPS=0 skips the sweeps and tunings (the longest part).
docs: build
	bash scripts/make-docs.sh $(BUILD_DIR)/trotlab $(OUT)/docs

PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD_DIR)

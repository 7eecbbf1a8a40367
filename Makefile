# fabsynth — top-level entry points. `make demo` and `make test` set everything up first.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps configure build test test-web web demo bench fuzz fuzz-long clean format

all: build

STEP = @bash scripts/step.sh

deps:
	$(STEP) deps bash scripts/install-deps.sh

configure: deps
	$(STEP) configure cmake -S . -B $(BUILD) $(CMAKE_FLAGS) --log-level=WARNING

build: configure
	$(STEP) build env -u MAKEFLAGS -u MAKELEVEL -u MFLAGS cmake --build $(BUILD) -j $(JOBS)

# The whole suite in one CTest run: GoogleTest, the scripts, and the browser tests of the web app
# (web.browser, run alone at the end; their npm dependencies are installed first).
test: build web
	$(STEP) web-test-deps bash scripts/web-deps.sh --tests
	$(STEP) ctest ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) --timeout 600

# The web app's npm dependencies (three.js → web/vendor/) and its browser tests (playwright-core
# driving Debian's chromium; node, npm and chromium come from FABSYNTH_WEB_DEPS=1 install-deps).
web:
	$(STEP) web-deps env FABSYNTH_WEB_DEPS=1 bash scripts/install-deps.sh
	$(STEP) web bash scripts/web-deps.sh

define browser_tests
$(STEP) web-test-deps bash scripts/web-deps.sh --tests
$(STEP) browser-tests node tests/web/run.mjs $(BUILD)/fabsynth out/web
endef

test-web: build web
	$(browser_tests)

demo: build web
	@bash scripts/demo.sh $(BUILD)/fabsynth out

bench: build
	@bash bench/run_all.sh $(BUILD)

fuzz: deps
	@cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DFABSYNTH_FUZZ=ON >/dev/null
	@cmake --build build-fuzz -j $(JOBS) --target fuzz_targets

# Every fuzz target for 10 minutes, seeded with the hostile corpus (bench/fuzz_long.sh).
fuzz-long: fuzz
	@bash bench/fuzz_long.sh 600

format:
	@find src tests bench -name '*.cpp' -o -name '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD) build-fuzz out

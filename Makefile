# shadelab — the two set-up commands are `make run` and `make test`.
BUILD     ?= build
JOBS      ?= $(shell nproc 2>/dev/null || echo 2)
STAMP     := $(BUILD)/.deps-installed

.PHONY: all deps build po glossary models test test-core test-asan fuzz fuzz-build fuzz-long run view bench deb test-deb test-options web web-serve test-web clean

all: build

# Installs the Debian packages (idempotent; re-checked when the script changes).
$(STAMP): scripts/install-deps.sh
	scripts/install-deps.sh
	@mkdir -p $(BUILD) && touch $@

deps: $(STAMP)

$(BUILD)/CMakeCache.txt: $(STAMP)
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# The message catalogue brought up to the sources: strings newly marked are added to po/ko.po
# untranslated (a test fails until they have their Korean), gone ones marked obsolete (docs/i18n.md).
po:
	scripts/po.sh update

# The glossary a teacher hands out, printed from i18n/glossary.json.
glossary:
	scripts/glossary.py > docs/ko/glossary.md

# Third-party test models from Debian packages, into a cache (not committed; tests skip without).
MODELS ?= .cache/models
models:
	@scripts/fetch-test-models.sh $(MODELS) || echo "models: could not fetch the test models; their tests will skip"

# A checkout with a browser build has it rebuilt first, so that the web test drives the page of
# these sources, not an older one.
test: build models
	@if [ -f $(WEB_BUILD)/CMakeCache.txt ]; then $(MAKE) --no-print-directory web; fi
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# Renders the chapter gallery into out/gallery/ and every demo scene in scenes/ into out/.
run: build
	@mkdir -p out
	$(BUILD)/shadelab gallery -o out/gallery
	@for s in scenes/*.json; do \
	    n=$$(basename $$s .json); \
	    $(BUILD)/shadelab render $$s -o out/$$n.png > /dev/null || exit $$?; \
	done
	@echo "the gallery: $(CURDIR)/out/gallery/index.html; demo images: $(CURDIR)/out/"

# The interactive viewer on the default scene (SCENE=path opens another).
view: build
	$(BUILD)/shadelab-view $(SCENE)

# Every bench scene on cpu and gl, side by side with Mesa's llvmpipe (glbench) and the shading
# floor (shadebench), built from ../shared/tools/glbench into build/anchors when it is there;
# the path tracer against Blender Cycles (../shared/tools/cycles-anchor) where blender is
# installed (scripts/install-deps.sh bench).
# Five rounds (each figure the best round's median): a shared host has slow spells.
ANCHORS ?= ../shared/tools/glbench
CYCLES_ANCHOR ?= ../shared/tools/cycles-anchor
ROUNDS ?= 5
bench: build
	@if [ -x $(ANCHORS)/build.sh ]; then $(ANCHORS)/build.sh $(BUILD)/anchors > /dev/null; \
	else echo "bench: $(ANCHORS) not found: timing shadelab alone"; fi
	$(BUILD)/shadelab bench --suite bench/suite.json --anchors $(BUILD)/anchors --rounds $(ROUNDS) \
	    $(if $(wildcard $(CYCLES_ANCHOR)/cornell.py),--cycles $(CYCLES_ANCHOR))

# libFuzzer on every loader (clang, ASan + UBSan; docs/fuzzing.md): FUZZ_SECONDS each.
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 60
fuzz-build: deps
	scripts/install-deps.sh fuzz
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DSHADELAB_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	    -DSHADELAB_BUILD_TESTS=OFF -DSHADELAB_WITH_GL=OFF -DSHADELAB_BUILD_VIEWER=OFF > /dev/null
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz-all
fuzz: fuzz-build
	scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

# The long campaign (not in CI; docs/fuzzing.md records its figures): every target for
# FUZZ_LONG_SECONDS each from the corpora kept in $(FUZZ_BUILD), FUZZ_PARALLEL at a time (one
# per core). 8 targets × 10 min on 2 cores: 40 minutes.
FUZZ_LONG_SECONDS ?= 600
FUZZ_PARALLEL ?= $(JOBS)
fuzz-long: fuzz-build
	FUZZ_PARALLEL=$(FUZZ_PARALLEL) scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_LONG_SECONDS)

# The Debian package of the install: build/shadelab_VERSION_amd64.deb (docs/building.md).
deb: build
	cd $(BUILD) && cpack -G DEB

# The .deb installed with apt on a clean Debian 12 root (mmdebstrap; root and Debian's mirror),
# where it renders the gallery and draws through GL.
test-deb: deb
	SHADELAB_REQUIRE_DEB=1 tests/package/clean_debian.sh $(BUILD)/shadelab_$$(sed -n 's/^project(shadelab VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)_amd64.deb

# The browser build (docs/web.md): the viewer's page on WebGL 2, built with Debian's emscripten
# into $(WEB_BUILD)/site; the native build draws the figures that have no scene for it.
WEB_BUILD ?= build-web
PORT      ?= 8765
# emscripten's own JavaScript tools need Debian's node-acorn, which NodeSource's node does not find.
WEB_ENV   := NODE_PATH=/usr/share/nodejs
web: build
	scripts/install-deps.sh web
	$(WEB_ENV) emcmake cmake -S . -B $(WEB_BUILD) -DCMAKE_BUILD_TYPE=Release -DSHADELAB_IMGUI_SOURCE=$(CURDIR)/.cache/imgui \
	    -DSHADELAB_NATIVE_BUILD=$(CURDIR)/$(BUILD) > /dev/null
	$(WEB_ENV) cmake --build $(WEB_BUILD) -j $(JOBS)
	@echo "the page: $(WEB_BUILD)/site/index.html (make web-serve serves it on 127.0.0.1:$(PORT))"

# Serves the page on http://127.0.0.1:$(PORT)/index.html until interrupted.
web-serve: web
	python3 web/serve.py $(WEB_BUILD)/site $(PORT)

# The page in headless Chromium (tests/web), checked against the native CLI.
test-web: web
	SHADELAB_WEB_SITE=$(CURDIR)/$(WEB_BUILD)/site SHADELAB_REQUIRE_WEB=1 ctest --test-dir $(BUILD) -L web --output-on-failure

# Every combination of the five build options configures with the targets it names; GL off with
# the tools is built and tested (scripts/option-matrix.sh, docs/building.md).
test-options: deps models
	scripts/option-matrix.sh build-options

# The libraries alone: no GL backends, no tools, none of the CPU renderer's accelerators
# (oneTBB, Highway, Embree), so that shadelab::core needs only GLM; built and tested on their own
# (docs/building.md).
CORE_BUILD ?= build-core
test-core: deps models
	cmake -S . -B $(CORE_BUILD) -DCMAKE_BUILD_TYPE=Release -DSHADELAB_WITH_GL=OFF -DSHADELAB_BUILD_CLI=OFF \
	    -DSHADELAB_BUILD_GALLERY=OFF -DSHADELAB_BUILD_VIEWER=OFF -DSHADELAB_WITH_TBB=OFF -DSHADELAB_WITH_HIGHWAY=OFF \
	    -DSHADELAB_WITH_EMBREE=OFF -DSHADELAB_BUILD_SHARED=OFF > /dev/null
	cmake --build $(CORE_BUILD) -j $(JOBS)
	ctest --test-dir $(CORE_BUILD) --output-on-failure -j $(JOBS)

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer (Mesa's and X's own
# leaks suppressed by tests/lsan.supp, nothing else). intercept_tls_get_addr=0: GCC 12's runtime
# takes a malloc'd dynamic-TLS block at offset 16 of a page for a pre-2.25 glibc header and its
# leak tracer then crashes at exit ("Tracer caught signal 11"), the same way on every run of that
# layout; without the interceptor the tracer reads no such header.
ASAN_BUILD ?= build-asan
test-asan: deps models
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	    -DSHADELAB_SANITIZE=address,undefined -DSHADELAB_BUILD_SHARED=OFF > /dev/null
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0:intercept_tls_get_addr=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	    ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS) --timeout 1200 -LE "web|docs"  # the page: make test-web; the pages' commands: make test

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) $(ASAN_BUILD) $(CORE_BUILD) $(WEB_BUILD) build-options out

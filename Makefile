# shadelab — the two set-up commands are `make run` and `make test`.
BUILD     ?= build
JOBS      ?= $(shell nproc 2>/dev/null || echo 2)
STAMP     := $(BUILD)/.deps-installed

.PHONY: all deps build test run bench clean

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

test: build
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

# Every bench scene on every backend (gl-fixed only where the scene is within GL 1.x).
bench: build
	@for s in bench/*.json; do \
	    for b in cpu gl gl-fixed; do \
	        $(BUILD)/shadelab bench $$s --backend $$b --frames 20 2>$(BUILD)/bench.err; rc=$$?; \
	        if [ $$rc -eq 2 ] && [ $$b = gl-fixed ]; then echo "backend=gl-fixed scene=$$(basename $$s .json) skipped: $$(cut -c11- $(BUILD)/bench.err)"; \
	        elif [ $$rc -ne 0 ]; then cat $(BUILD)/bench.err; exit $$rc; fi; \
	    done; \
	done

clean:
	rm -rf $(BUILD) out

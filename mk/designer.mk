# mk/designer.mk - the browser kick designer (designer/, docs/designer.md).
#   make designer        build the page and serve it on http://127.0.0.1:$(DESIGNER_PORT)/
#                        (a local static server, designer/serve.py; Ctrl-C stops it)
#   make designer-site   build only: build/designer/site/ (index.html, main.js bundle,
#                        bezkick.js + bezkick.wasm = engine + loader + cJSON, motions/)
#   make designer-test   drive the page in headless Chromium (designer/test/designer_test.mjs):
#                        load motions/kick_long.json, place a ball, play, edit a control point,
#                        save; the page's joint angles must equal `bezkick-motion sample
#                        --joints` within 1e-4 rad and the saved file must pass
#                        `bezkick-motion check` and bezkickd (in a private network
#                        namespace) must load it. Leaves build/designer/screenshot.png,
#                        joints.json and saved.json.
# Dependencies install themselves: Debian's emscripten, chromium, dpkg-dev (designer-deps,
# tools/install-deps.sh --designer), cJSON's source from Debian (tools/fetch-cjson-source.sh),
# the npm packages of designer/package-lock.json (npm ci into build/designer/npm, so
# node_modules and the bundle stay in build/).

DESIGNER_DIR := $(BUILD)/designer
DESIGNER_SITE := $(DESIGNER_DIR)/site
DESIGNER_NPM := $(DESIGNER_DIR)/npm
DESIGNER_PORT ?= 8642
DESIGNER_DEPS_STAMP := $(DESIGNER_DIR)/.deps-ok
# mk/motion.mk is included after this file: its variables are not set yet here.
DESIGNER_MOTION_TOOL := $(BIN)/bezkick-motion
DESIGNER_BEZKICKD := $(BIN)/bezkickd
DESIGNER_MOTIONS := $(filter-out %.schema.json,$(wildcard motions/*.json))
CJSON_SRC_DIR := $(DESIGNER_DIR)/cjson
# Debian's node (nodesource's too) does not look in /usr/share/nodejs, where Debian's
# emscripten finds its acorn (node-acorn).
EMCC := NODE_PATH=/usr/share/nodejs emcc
DESIGNER_EXPORTS := _bkd_create,_bkd_destroy,_bkd_version,_bkd_validate,_bkd_evaluate,_bkd_region_grid,_bkd_mirror_difference,_malloc,_free
# The engine's own flags (-ffp-contract=off: the host build rounds alike) and warnings.
EMCC_FLAGS := -O2 -ffp-contract=off -std=c99 -Wall -Wextra -Werror -D_POSIX_C_SOURCE=200809L \
	-sMODULARIZE=1 -sEXPORT_NAME=createBezkick -sENVIRONMENT=web -sALLOW_MEMORY_GROWTH=1 \
	-sTOTAL_STACK=1048576 -sEXPORTED_FUNCTIONS=$(DESIGNER_EXPORTS) \
	-sEXPORTED_RUNTIME_METHODS=ccall,cwrap,UTF8ToString

$(DESIGNER_DEPS_STAMP): tools/install-deps.sh
	@mkdir -p $(@D)
	@tools/install-deps.sh --designer --check || tools/install-deps.sh --designer
	@touch $@
designer-deps: $(DESIGNER_DEPS_STAMP)

$(CJSON_SRC_DIR)/cJSON.c: tools/fetch-cjson-source.sh tools/lib/debian-src-apt.sh | $(DESIGNER_DEPS_STAMP)
	tools/fetch-cjson-source.sh $(CJSON_SRC_DIR)
	@touch $@

$(DESIGNER_SITE)/bezkick.js: designer/wasm/bkd_api.c $(ENGINE_SRC) $(ENGINE_HDR) $(LOADER_SRC) \
		$(wildcard $(LOADER_DIR)/*.h) $(CJSON_SRC_DIR)/cJSON.c mk/designer.mk | $(DESIGNER_DEPS_STAMP)
	@mkdir -p $(@D)
	$(EMCC) $(EMCC_FLAGS) -I$(ENGINE_DIR) -I$(LOADER_DIR) -I$(CJSON_SRC_DIR) -I$(CJSON_SRC_DIR)/cjson \
		designer/wasm/bkd_api.c $(ENGINE_SRC) $(LOADER_SRC) $(CJSON_SRC_DIR)/cJSON.c -o $@

# npm ci in build/: the lock file is the project's, the packages land outside the tree.
$(DESIGNER_NPM)/.ok: designer/package.json designer/package-lock.json | $(DESIGNER_DEPS_STAMP)
	@mkdir -p $(@D)
	cp designer/package.json designer/package-lock.json $(@D)/
	cd $(@D) && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error
	@touch $@

DESIGNER_JS := $(wildcard designer/src/*.js)
$(DESIGNER_SITE)/main.js: $(DESIGNER_JS) $(DESIGNER_NPM)/.ok
	@mkdir -p $(@D)
	NODE_PATH=$(abspath $(DESIGNER_NPM))/node_modules $(DESIGNER_NPM)/node_modules/.bin/esbuild \
		designer/src/main.js --bundle --format=esm --target=es2020 --log-level=warning --outfile=$@

# The page's motion list: every motion of motions/ (the same files bezkickd loads).
$(DESIGNER_SITE)/.static: designer/index.html designer/style.css $(DESIGNER_MOTIONS)
	@mkdir -p $(DESIGNER_SITE)/motions
	cp designer/index.html designer/style.css $(DESIGNER_SITE)/
	rm -f $(DESIGNER_SITE)/motions/*.json
	cp $(DESIGNER_MOTIONS) $(DESIGNER_SITE)/motions/
	$(PYTHON) -c 'import json,sys; print(json.dumps(sorted(a.rsplit("/",1)[-1] for a in sys.argv[1:])))' \
		$(DESIGNER_MOTIONS) > $(DESIGNER_SITE)/motions/index.json
	@touch $@

designer-site: $(DESIGNER_SITE)/bezkick.js $(DESIGNER_SITE)/main.js $(DESIGNER_SITE)/.static

designer: designer-site
	$(PYTHON) designer/serve.py --port $(DESIGNER_PORT) $(DESIGNER_SITE)

designer-test: designer-site $(DESIGNER_MOTION_TOOL) $(DESIGNER_BEZKICKD)
	node designer/test/designer_test.mjs --site $(DESIGNER_SITE) --out $(DESIGNER_DIR) \
		--motion-tool $(DESIGNER_MOTION_TOOL) --bezkickd $(DESIGNER_BEZKICKD) --npm $(abspath $(DESIGNER_NPM))/node_modules

CHECK_TARGETS += designer-test
CHECK_BUILD += designer-site
CHECK_TOOLS += $(DESIGNER_DEPS_STAMP)
.PHONY: designer designer-site designer-test designer-deps

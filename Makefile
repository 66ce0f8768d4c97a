# bezkick - one entry point: make, make check, make demo, make nao, make bench.
#
# Layout of build/ (git-ignored):
#   build/host/      host engine library libbezkick.a (+ loader, objects)
#   build/asan/      the same with AddressSanitizer + UBSan, used by the host unit tests
#   build/nao-v5/    32-bit Nao V3-V5 build (-m32 -march=bonnell), also runs the unit tests
#   build/nao-v6/    x86-64 Nao V6 build (-march=silvermont)
#   build/gen/       generated code (lcm-gen, idlc): never committed
#   build/bin/       host programs
# Parts owned by later subsystems live in mk/*.mk and add themselves to the target lists.

SHELL := /bin/bash
.DEFAULT_GOAL := all
# Debian's interpreter (numpy, scipy, matplotlib, jsonschema come from its packages).
PYTHON := /usr/bin/python3
BUILD := build
BIN := $(BUILD)/bin

# The dependency check runs tools/install-deps.sh by itself when something is missing.
DEPS_STAMP := $(BUILD)/.deps-ok
$(DEPS_STAMP): tools/install-deps.sh
	@mkdir -p $(BUILD)
	@tools/install-deps.sh --check || tools/install-deps.sh
	@touch $@
deps: $(DEPS_STAMP)

# ---------------------------------------------------------------------------- engine
ENGINE_DIR := firmware/engine
ENGINE_SRC := $(sort $(wildcard $(ENGINE_DIR)/*.c))
ENGINE_HDR := $(wildcard $(ENGINE_DIR)/*.h)
ENGINE_WARN := -std=c99 -Wall -Wextra -Wpedantic -Wdouble-promotion -Wshadow -Werror
OPT := -O2 -g
# -ffp-contract=off: no fused multiply-add, so the host, V5 and V6 builds and the golden traces
# round alike.
FP := -ffp-contract=off
CFLAGS_host := $(OPT) $(FP)
CFLAGS_asan := -O1 -g $(FP) -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
CFLAGS_nao-v5 := $(OPT) $(FP) -m32 -march=bonnell -mtune=bonnell -mfpmath=sse
CFLAGS_nao-v6 := $(OPT) $(FP) -march=silvermont -mtune=silvermont
# The engine's own objects (not the asan build's): -O3 (issue 25: V6 17,069 -> ~15,700
# instructions per kick frame, the commands bit-identical: `make bench-engine-dump`), and
# -fno-math-errno (the engine never reads errno: sqrtf is one instruction, no wrapper call),
# -fno-plt (libm called through the GOT directly).
ENGINE_OPT := -O3 -fno-math-errno -fno-plt
ENGINE_OPT_host := $(ENGINE_OPT)
ENGINE_OPT_nao-v5 := $(ENGINE_OPT)
ENGINE_OPT_nao-v6 := $(ENGINE_OPT)
LDFLAGS_asan := -fsanitize=address,undefined
LDFLAGS_nao-v5 := -m32
VARIANTS := host asan nao-v5 nao-v6

# Loader (cJSON; outside the pure engine) and the tools' shared C code.
LOADER_DIR := firmware/loader
LOADER_SRC := $(sort $(wildcard $(LOADER_DIR)/*.c))
LOADER_WARN := -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Werror -D_POSIX_C_SOURCE=200809L

define variant_rules
$(BUILD)/$(1)/engine/%.o: $(ENGINE_DIR)/%.c $(ENGINE_HDR) | $(DEPS_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $$(ENGINE_WARN) $$(CFLAGS_$(1)) $$(ENGINE_OPT_$(1)) -c $$< -o $$@
$(BUILD)/$(1)/libbezkick.a: $(patsubst $(ENGINE_DIR)/%.c,$(BUILD)/$(1)/engine/%.o,$(ENGINE_SRC))
	@rm -f $$@
	$$(AR) rcs $$@ $$^
$(BUILD)/$(1)/loader/%.o: $(LOADER_DIR)/%.c $(wildcard $(LOADER_DIR)/*.h) $(ENGINE_HDR) | $(DEPS_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $$(LOADER_WARN) $$(CFLAGS_$(1)) -I$(ENGINE_DIR) -c $$< -o $$@
$(BUILD)/$(1)/libbezkick_loader.a: $(patsubst $(LOADER_DIR)/%.c,$(BUILD)/$(1)/loader/%.o,$(LOADER_SRC))
	@rm -f $$@
	$$(AR) rcs $$@ $$^
endef
$(foreach v,$(VARIANTS),$(eval $(call variant_rules,$(v))))

lib: $(BUILD)/host/libbezkick.a $(BUILD)/host/libbezkick_loader.a
nao: $(BUILD)/nao-v5/libbezkick.a $(BUILD)/nao-v6/libbezkick.a

# ---------------------------------------------------------------------------- unit tests
# Every tests/unit/test_*.c is one cmocka program linked with the engine, the loader, cJSON
# and libm. Tests find their data relative to the repository root (they run from there).
UNIT_SRC := $(sort $(wildcard tests/unit/test_*.c))
UNIT_NAMES := $(patsubst tests/unit/%.c,%,$(UNIT_SRC))
UNIT_HELPERS := $(sort $(wildcard tests/unit/support/*.c))
TEST_CFLAGS := -std=c99 -Wall -Wextra -Wshadow -Werror -D_POSIX_C_SOURCE=200809L \
	-I$(ENGINE_DIR) -I$(LOADER_DIR) -Itests/unit/support
TEST_LIBS := -lcmocka -lcjson -lm

define unit_rules
$(BUILD)/$(1)/tests/%: tests/unit/%.c $(UNIT_HELPERS) $(wildcard tests/unit/support/*.h) $(BUILD)/$(1)/libbezkick_loader.a $(BUILD)/$(1)/libbezkick.a
	@mkdir -p $$(@D)
	$$(CC) $$(TEST_CFLAGS) $$(CFLAGS_$(1)) $$< $(UNIT_HELPERS) $(BUILD)/$(1)/libbezkick_loader.a $(BUILD)/$(1)/libbezkick.a $$(LDFLAGS_$(1)) $(TEST_LIBS) -o $$@
endef
$(foreach v,host asan nao-v5,$(eval $(call unit_rules,$(v))))

UNIT_BINS_asan := $(addprefix $(BUILD)/asan/tests/,$(UNIT_NAMES))
UNIT_BINS_32 := $(addprefix $(BUILD)/nao-v5/tests/,$(UNIT_NAMES))

# Run the test programs side by side (CHECK_JOBS at a time), each one's output printed whole
# in order; fail at the end if any failed.
CHECK_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
check-unit-asan: $(UNIT_BINS_asan)
	@tools/run-tests.sh -j $(CHECK_JOBS) $(UNIT_BINS_asan)
check-unit-32: $(UNIT_BINS_32)
	@tools/run-tests.sh -j $(CHECK_JOBS) $(UNIT_BINS_32)

# The engine references no allocator, no stdio and no double-precision libm routine.
check-nm: $(BUILD)/host/libbezkick.a $(BUILD)/nao-v5/libbezkick.a $(BUILD)/nao-v6/libbezkick.a
	@tools/check-engine-symbols.sh $^

# ---------------------------------------------------------------------------- programs
$(BIN):
	@mkdir -p $@

# Subsystem fragments add to these.
ALL_TARGETS := lib nao
CHECK_TARGETS := check-nm check-unit-asan check-unit-32
# What the check targets build (programs, generated code, the page): make check builds these
# first, CHECK_JOBS at a time, then runs the targets one by one. Subsystem fragments add theirs.
CHECK_BUILD := $(UNIT_BINS_asan) $(UNIT_BINS_32)
# Installers the checks need, run before the parallel build.
CHECK_TOOLS := $(DEPS_STAMP)
BENCH_TARGETS :=
include $(sort $(wildcard mk/*.mk))

all: $(ALL_TARGETS)

# The README's test command: builds everything, runs every test. Stops at the first failure.
# Tools first, one at a time (apt and pip must not run side by side); then everything the
# checks build, in parallel; then the checks, one by one, each with its wall time.
check:
	@$(MAKE) --no-print-directory $(CHECK_TOOLS)
	@t0=$$(date +%s); $(MAKE) --no-print-directory -j$(CHECK_JOBS) all $(CHECK_BUILD) && \
	  echo "==== build for make check (-j$(CHECK_JOBS)): $$(( $$(date +%s) - t0 )) s"
	@start=$$(date +%s); for t in $(CHECK_TARGETS); do t0=$$(date +%s); echo "==== make $$t"; \
	  $(MAKE) --no-print-directory $$t || exit 1; echo "==== $$t: $$(( $$(date +%s) - t0 )) s"; done; \
	  echo "==== make check: all passed in $$(( $$(date +%s) - start )) s (after the build)"

bench: all
	@for t in $(BENCH_TARGETS); do $(MAKE) --no-print-directory $$t || exit 1; done

clean:
	rm -rf $(BUILD)

.PHONY: all deps lib nao check bench clean check-nm check-unit-asan check-unit-32
.DELETE_ON_ERROR:

# The symbol check must be able to fail: an object that calls sin() and malloc() is rejected.
check-nm-selftest: | $(DEPS_STAMP)
	@mkdir -p $(BUILD)/nmtest
	@printf '#include <math.h>\n#include <stdlib.h>\ndouble f(double x){void *p=malloc(4);free(p);return sin(x);}\n' > $(BUILD)/nmtest/bad.c
	@$(CC) -c $(BUILD)/nmtest/bad.c -o $(BUILD)/nmtest/bad.o && rm -f $(BUILD)/nmtest/bad.a && $(AR) rcs $(BUILD)/nmtest/bad.a $(BUILD)/nmtest/bad.o
	@if tools/check-engine-symbols.sh $(BUILD)/nmtest/bad.a 2>/dev/null; then echo "check-nm-selftest: the check accepted sin/malloc" >&2; exit 1; else echo "check-nm-selftest: ok (sin and malloc rejected)"; fi
.PHONY: check-nm-selftest
CHECK_TARGETS += check-nm-selftest

# mk/fixed.mk - the Q16.16 fixed-point build of the engine (bk_real = fix16_t, libfixmath).
#   make fixed              build/fixed/libbezkick.a (host x86-64) and build/fixed-32/libbezkick.a
#                           (-m32, Nao V3-V5 CPU), plus their loaders; link with -llibfixmath
#                           (and build/fixed-asan/, the same under ASan + UBSan, for the tests)
#   make check-real-ops     tools/check-real-ops.py: no bare * or /, no mixed operand types, no
#                           float on bk_real in any engine file (clang AST), and its self-test
#   make check-fixed-nofp   the fixed libraries (and the libfixmath objects they use) contain no
#                           x87 / SSE / AVX instruction and no soft-float call; self-test
#   make check-fixed        the scalar layer's tests (error bounds of mul, div, sqrt, sin, cos,
#                           atan2, asin, acos; overflow -> insane, never wrapped) and the fixed
#                           vs float comparison (tools/fixed_compare.py: golden kick, FK, IK,
#                           Bezier) on the three fixed builds
#   make golden-fixed       only the golden comparison, with the figures
#   build/bin/bezkickd-fixed  bezkickd on the fixed engine (same options as bezkickd)
#   make bench-fixed        instructions per frame of bk_engine_step, float and fixed (callgrind)
#
# The engine objects of the fixed build are compiled with -mgeneral-regs-only: no FP or SSE
# register exists for them, so a float operation that slipped in fails to compile or link.
# -fwrapv: the overflow value (bk_real.h) stays insane when a sane value is added to it.

# fixed-asan: the host fixed build under AddressSanitizer + UBSan, for the tests only.
FIXED_VARIANTS := fixed fixed-32 fixed-asan
FIXED_DEFS := -DBK_REAL_FIX16 -fwrapv
CFLAGS_fixed := $(OPT) $(FIXED_DEFS)
CFLAGS_fixed-32 := $(OPT) $(FIXED_DEFS) -m32 -march=bonnell -mtune=bonnell
CFLAGS_fixed-asan := -O1 -g $(FIXED_DEFS) -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
LDFLAGS_fixed-32 := -m32
LDFLAGS_fixed-asan := -fsanitize=address,undefined
FIXED_ENGINE_FLAGS := -mgeneral-regs-only
ENGINE_OPT_fixed := -O3
ENGINE_OPT_fixed-32 := -O3
FIXED_LIBS := -llibfixmath
LIBFIXMATH_A_fixed := /usr/lib/x86_64-linux-gnu/liblibfixmath.a
LIBFIXMATH_A_fixed-32 := /usr/lib/i386-linux-gnu/liblibfixmath.a

define fixed_rules
$(BUILD)/$(1)/engine/%.o: $(ENGINE_DIR)/%.c $(ENGINE_HDR) | $(DEPS_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $$(ENGINE_WARN) $$(CFLAGS_$(1)) $$(FIXED_ENGINE_FLAGS) $$(ENGINE_OPT_$(1)) -c $$< -o $$@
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
$(foreach v,$(FIXED_VARIANTS),$(eval $(call fixed_rules,$(v))))

fixed: $(foreach v,$(FIXED_VARIANTS),$(BUILD)/$(v)/libbezkick.a $(BUILD)/$(v)/libbezkick_loader.a)
ALL_TARGETS += fixed

# ---------------------------------------------------------------------------- operator rules
REAL_OPS := tools/check-real-ops.py
check-real-ops: | $(DEPS_STAMP)
	@$(PYTHON) $(REAL_OPS) $(ENGINE_SRC)
	@mkdir -p $(BUILD)/realops
	@printf '#include "bk_vec3.h"\nbk_real f(bk_real a, bk_real b, int i) { a++; return a * b + a / b + (bk_real)i + 0.5f; }\n' > $(BUILD)/realops/bad.c
	@out=$$($(PYTHON) $(REAL_OPS) --root $(BUILD)/realops -I$(ENGINE_DIR) $(BUILD)/realops/bad.c 2>&1); \
	for want in "bare '\*'" "bare '/'" "'++'" "int converted" "float converted"; do \
	  echo "$$out" | grep -q "$$want" || { echo "check-real-ops self-test: '$$want' not reported in:" >&2; echo "$$out" >&2; exit 1; }; done; \
	echo "check-real-ops self-test: ok (bare *, /, ++, int and float operands rejected)"
CHECK_TARGETS += check-real-ops

# ---------------------------------------------------------------------------- no FP instruction
NOFP := tools/check-no-fp.sh
check-fixed-nofp: $(BUILD)/fixed/libbezkick.a $(BUILD)/fixed-32/libbezkick.a | $(DEPS_STAMP)
	@$(NOFP) $(BUILD)/fixed/libbezkick.a $(BUILD)/fixed-32/libbezkick.a
	@tools/check-engine-symbols.sh $(BUILD)/fixed/libbezkick.a $(BUILD)/fixed-32/libbezkick.a
	@$(NOFP) --members fix16.c.o,fix16_sqrt.c.o $(LIBFIXMATH_A_fixed) $(LIBFIXMATH_A_fixed-32)
	@if $(NOFP) $(BUILD)/host/libbezkick.a >/dev/null 2>&1; then \
	  echo "check-fixed-nofp self-test: the float library passed" >&2; exit 1; \
	else echo "check-fixed-nofp self-test: ok (the float library is rejected)"; fi
CHECK_TARGETS += check-fixed-nofp
CHECK_BUILD += $(BUILD)/fixed/libbezkick.a $(BUILD)/fixed-32/libbezkick.a
.PHONY: fixed check-real-ops check-fixed-nofp

# ---------------------------------------------------------------------------- fixed vs float
# One probe program, built against each library (tests/fixed/bk_fixed_probe.c).
PROBE_WARN := -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Werror -D_POSIX_C_SOURCE=200809L
$(BUILD)/host/tests/bk_fixed_probe: tests/fixed/bk_fixed_probe.c $(ENGINE_HDR) $(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a
	@mkdir -p $(@D)
	$(CC) $(PROBE_WARN) $(CFLAGS_host) -I$(ENGINE_DIR) -I$(LOADER_DIR) $< $(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a -lcjson -lm -o $@
define fixed_probe_rules
$(BUILD)/$(1)/tests/bk_fixed_probe: tests/fixed/bk_fixed_probe.c $(ENGINE_HDR) $(BUILD)/$(1)/libbezkick_loader.a $(BUILD)/$(1)/libbezkick.a
	@mkdir -p $$(@D)
	$$(CC) $(PROBE_WARN) $$(CFLAGS_$(1)) -I$(ENGINE_DIR) -I$(LOADER_DIR) $$< $(BUILD)/$(1)/libbezkick_loader.a $(BUILD)/$(1)/libbezkick.a $$(LDFLAGS_$(1)) $(FIXED_LIBS) -lcjson -lm -o $$@
endef
$(foreach v,$(FIXED_VARIANTS),$(eval $(call fixed_probe_rules,$(v))))
FIXED_PROBES := $(BUILD)/host/tests/bk_fixed_probe $(foreach v,$(FIXED_VARIANTS),$(BUILD)/$(v)/tests/bk_fixed_probe)

# ---------------------------------------------------------------------------- tests
define fixed_test_rules
$(BUILD)/$(1)/tests/test_real_fix16: tests/fixed/test_real_fix16.c $(ENGINE_HDR) $(BUILD)/$(1)/libbezkick.a
	@mkdir -p $$(@D)
	$$(CC) $(PROBE_WARN) $$(CFLAGS_$(1)) -I$(ENGINE_DIR) $$< $(BUILD)/$(1)/libbezkick.a $$(LDFLAGS_$(1)) $(FIXED_LIBS) -lcmocka -lm -o $$@
endef
$(foreach v,$(FIXED_VARIANTS),$(eval $(call fixed_test_rules,$(v))))
FIXED_UNIT := $(foreach v,$(FIXED_VARIANTS),$(BUILD)/$(v)/tests/test_real_fix16)

FIXED_COMPARE := $(PYTHON) tools/fixed_compare.py --float $(BUILD)/host/tests/bk_fixed_probe \
	$(foreach v,$(FIXED_VARIANTS),--fixed $(BUILD)/$(v)/tests/bk_fixed_probe)
golden-fixed: $(FIXED_PROBES) | $(DEPS_STAMP)
	@$(FIXED_COMPARE) --only kick
check-fixed: $(FIXED_UNIT) $(FIXED_PROBES) | $(DEPS_STAMP)
	@for t in $(FIXED_UNIT); do echo "== $$t"; $$t || exit 1; done
	@$(FIXED_COMPARE)
ALL_TARGETS += $(FIXED_UNIT) $(FIXED_PROBES)
CHECK_TARGETS += check-fixed
CHECK_BUILD += $(FIXED_UNIT) $(FIXED_PROBES)
.PHONY: golden-fixed check-fixed

# ---------------------------------------------------------------------------- bezkickd-fixed
# The runtime (mk/runtime.mk's sources) compiled against the fixed engine; the bus library is
# the host one (it knows no bk_real). `bezkickd-fixed --help` and its start-up line say so.
# mk/runtime.mk is read after this file: its variables in prerequisites wait for the second
# expansion ($$).
.SECONDEXPANSION:
# -Wfloat-conversion (an error with RT_WARN's -Werror): a float where the engine takes a bk_real
# is an integer conversion in this build (fix16_t), which silently truncated the request's
# direction to whole radians once (docs/engine.md "Fixed point (Q16.16)", check-fixed-runtime).
$(BUILD)/fixed/runtime/%.o: $$(RT_DIR)/%.c $$(RT_HDR) $$(BUS_HDR) $(ENGINE_HDR) $(wildcard $(LOADER_DIR)/*.h) | $$(BUS_GEN)
	@mkdir -p $(@D)
	$(CC) $(RT_WARN) -Wfloat-conversion $(CFLAGS_fixed) $(RT_INC) -c $< -o $@
$(BUILD)/fixed/libbezkick_runtime.a: $$(patsubst $$(RT_DIR)/%.c,$(BUILD)/fixed/runtime/%.o,$$(RT_LIB_SRC))
	@rm -f $@
	$(AR) rcs $@ $^
$(BUILD)/fixed/bin/bezkickd: $(BUILD)/fixed/runtime/bezkickd.o $(BUILD)/fixed/libbezkick_runtime.a \
	  $(BUILD)/fixed/libbezkick_loader.a $(BUILD)/fixed/libbezkick.a $$(BUS_LIB)
	@mkdir -p $(@D)
	$(CC) $^ $(BUS_LIBS) $(FIXED_LIBS) -lcjson -lm -o $@
$(BIN)/bezkickd-fixed: $(BUILD)/fixed/bin/bezkickd | $(BIN)
	cp $< $@.tmp && mv -f $@.tmp $@
ALL_TARGETS += $(BIN)/bezkickd-fixed
# The request conversion and the either-foot choice in this build (a float is no bk_real).
$(BUILD)/fixed/tests/test_rt_request_fixed: tests/fixed/test_rt_request_fixed.c $(BUILD)/fixed/libbezkick_runtime.a \
	  $(BUILD)/fixed/libbezkick_loader.a $(BUILD)/fixed/libbezkick.a $$(BUS_LIB)
	@mkdir -p $(@D)
	$(CC) $(RT_WARN) $(CFLAGS_fixed) $(RT_INC) $< $(BUILD)/fixed/libbezkick_runtime.a $(BUILD)/fixed/libbezkick_loader.a \
	  $(BUILD)/fixed/libbezkick.a $(BUS_LIB) $(BUS_LIBS) $(FIXED_LIBS) -lcjson -lcmocka -lm -o $@
check-fixed-runtime: $(BUILD)/fixed/tests/test_rt_request_fixed
	$<
ALL_TARGETS += $(BUILD)/fixed/tests/test_rt_request_fixed
CHECK_TARGETS += check-fixed-runtime
CHECK_BUILD += $(BUILD)/fixed/tests/test_rt_request_fixed
.PHONY: check-fixed-runtime

# ---------------------------------------------------------------------------- SIL
# The same straight kicks against bezkickd and bezkickd-fixed (tools/fixed_sil.py): the fixed
# firmware's mean ball distance and direction deviation inside the float one's seed spread,
# no more falls. FIXED_SIL_N seeds (4 in make check, ~10 s; more by hand).
FIXED_SIL_N ?= 4
check-fixed-sil: $(BIN)/bezkickd $(BIN)/bezkickd-fixed $(BIN)/nao_sim | $(DEPS_STAMP)
	$(PYTHON) tools/fixed_sil.py --n $(FIXED_SIL_N) --check
CHECK_TARGETS += check-fixed-sil
CHECK_BUILD += $(BIN)/bezkickd-fixed
.PHONY: check-fixed-sil

# ---------------------------------------------------------------------------- bench
# bench/bench_engine.c on the fixed engine; instructions per frame by callgrind for both
# builds (kick minus the loop without stepping, over the frames), as in bench-engine.
BENCH_ENGINE_FIXED := $(BUILD)/fixed/bench/bench_engine
$(BENCH_ENGINE_FIXED): bench/bench_engine.c $(ENGINE_HDR) $(BUILD)/fixed/libbezkick_loader.a $(BUILD)/fixed/libbezkick.a | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Wshadow -Werror -D_POSIX_C_SOURCE=200809L $(CFLAGS_fixed) \
		-I$(ENGINE_DIR) -I$(LOADER_DIR) $< $(BUILD)/fixed/libbezkick_loader.a \
		$(BUILD)/fixed/libbezkick.a $(FIXED_LIBS) -lcjson -lm -o $@
bench-fixed: $(BENCH_ENGINE) $(BENCH_ENGINE_FIXED)
	@set -e; d=$(BUILD)/bench; mkdir -p $$d; line="bench-fixed: bk_engine_step instructions per frame (callgrind):"; \
	for b in float:$(BENCH_ENGINE) fixed:$(BENCH_ENGINE_FIXED); do \
	  n=$${b%%:*}; p=$${b#*:}; \
	  valgrind --tool=callgrind --callgrind-out-file=$$d/cg.$$n.1.out $$p --count 1 >/dev/null 2>$$d/cg.$$n.1.log; \
	  valgrind --tool=callgrind --callgrind-out-file=$$d/cg.$$n.0.out $$p --count 0 >/dev/null 2>$$d/cg.$$n.0.log; \
	  f=$$($$p --frames); i1=$$(grep -m1 '^summary:' $$d/cg.$$n.1.out | awk '{print $$2}'); \
	  i0=$$(grep -m1 '^summary:' $$d/cg.$$n.0.out | awk '{print $$2}'); \
	  line="$$line $$n $$(( (i1 - i0) / f ))"; done; \
	echo "$$line (over the forward kick, both balancers; host build, engine at -O3; the fixed build as it would run without an FPU)"; \
	$(BENCH_ENGINE_FIXED) --time | sed 's/^bench-engine:/bench-fixed (Q16.16):/'
ALL_TARGETS += $(BENCH_ENGINE_FIXED)
BENCH_TARGETS += bench-fixed
.PHONY: bench-fixed

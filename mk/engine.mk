# mk/engine.mk - the engine part (Algorithm 1, balancers): golden trace and benchmark.
#   make golden-engine   regenerate tests/golden/kick_forward_engine.csv from the host build
#                        (after an intended change; commit it with the reason)
#   make bench-engine    cost of bk_engine_step over the forward kick: median / p99 ns per
#                        frame, sizeof(bk_engine), and one line per build (host, nao-v6,
#                        nao-v5, nao-v6 stand, fixed): mean instructions per frame (callgrind,
#                        baseline subtracted)
#   make bench-plan      cost of a kick request in its frame (bk_engine_start: the plan), per
#                        family, and the slowest case's instructions on the Nao builds
#   make bench-engine-dump  every command of the bench's runs, hex floats (bit-identity)
#   make bench-plan-dump    every output of the planner over its regions, raw hex (bit-identity)
#   make check-bench-engine  (in make check) the bench's kick starts and runs, and two bench-plan cases plan, untimed
#   make report-feet     swing sole against the standing sole and the floor, every frame, over
#                        directions x region corners x balancing (bench/feet_clearance.c)
#   make check-feet      the same, failing when a swing sole digs into the floor or a family touches
#                        beyond tests/data/feet_known_touching.txt (in make check)

golden-engine: $(BUILD)/host/tests/test_engine_golden
	BK_GOLDEN_UPDATE=1 $(BUILD)/host/tests/test_engine_golden

BENCH_ENGINE := $(BUILD)/bench/bench_engine
$(BENCH_ENGINE): bench/bench_engine.c $(ENGINE_HDR) $(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Wshadow -Werror -D_POSIX_C_SOURCE=200809L $(CFLAGS_host) \
		-I$(ENGINE_DIR) -I$(LOADER_DIR) $< $(BUILD)/host/libbezkick_loader.a \
		$(BUILD)/host/libbezkick.a -lcjson -lm -o $@

# The same bench built for the Nao targets (V6 x86-64 Silvermont, V5 32-bit Bonnell): their
# instruction counts under callgrind on this machine (the instruction mix of the Nao builds).
$(BUILD)/bench/bench_engine_%: bench/bench_engine.c $(ENGINE_HDR) $(BUILD)/%/libbezkick_loader.a $(BUILD)/%/libbezkick.a | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Wshadow -Werror -D_POSIX_C_SOURCE=200809L $(CFLAGS_$*) \
		-I$(ENGINE_DIR) -I$(LOADER_DIR) $< $(BUILD)/$*/libbezkick_loader.a \
		$(BUILD)/$*/libbezkick.a $(LDFLAGS_$*) -lcjson -lm -o $@

# callgrind counts instructions exactly (deterministic, also under load); the bench runs the
# kick once with stepping and once without (the baseline: loading, set-up, the sensor loop) and
# the difference divided by the frame count is the engine's mean cost per frame over the whole
# kick (not a median). "nao-v6 stand": the same for standing frames (no request: the stand
# move from init, then holding the pose). "fixed": the Q16.16 build (host, as it would run
# without an FPU). Goals (issue 25): V6 <= 15000 per kick frame, <= 5000 per standing frame,
# fixed <= 60000; host and V5 reported.
# The Nao builds run with glibc's CPU dispatch limited to what their Atoms have (no AVX, AVX2,
# FMA, BMI: Silvermont and Bonnell): libm's sincosf/acosf and memcpy/memset then take the SSE2
# code the robot runs (this machine's FMA sincosf is ~14 instructions a call shorter: the V6
# figure understated the robot's by ~450 before; issue 25).
NAO_GLIBC_TUNABLES := glibc.cpu.hwcaps=-AVX,-AVX2,-FMA,-FMA4,-AVX512F,-BMI1,-BMI2,-LZCNT,-AVX_Fast_Unaligned_Load
BENCH_ENGINE_FIXED_BIN := $(BUILD)/fixed/bench/bench_engine
bench-engine: $(BENCH_ENGINE) $(BUILD)/bench/bench_engine_nao-v6 $(BUILD)/bench/bench_engine_nao-v5 $(BENCH_ENGINE_FIXED_BIN)
	@$(BENCH_ENGINE) --time
	@set -e; d=$(BUILD)/bench; \
	  for v in host nao-v6 nao-v5 nao-v6:stand fixed; do \
	    b=$(BUILD)/bench/bench_engine_$${v%%:*}; m=""; name=$$v; goal=""; tun="$(NAO_GLIBC_TUNABLES)"; \
	    case $$v in host) b=$(BENCH_ENGINE); tun="";; fixed) b=$(BENCH_ENGINE_FIXED_BIN); tun=""; goal=" (goal <= 60000)";; \
	      nao-v6:stand) m=--stand; name="nao-v6 stand"; goal=" (goal <= 5000)";; nao-v6) goal=" (goal <= 15000)";; esac; \
	    t=$$(echo $$v | tr : .); \
	    env GLIBC_TUNABLES="$$tun" valgrind --tool=callgrind --callgrind-out-file=$$d/cg.engine.$$t.out $$b $$m --count 1 >/dev/null 2>$$d/cg.engine.$$t.log; \
	    env GLIBC_TUNABLES="$$tun" valgrind --tool=callgrind --callgrind-out-file=$$d/cg.base.$$t.out $$b $$m --count 0 >/dev/null 2>$$d/cg.base.$$t.log; \
	    frames=$$($$b $$m --frames); \
	    ie=$$(grep -m1 '^summary:' $$d/cg.engine.$$t.out | awk '{print $$2}'); \
	    ib=$$(grep -m1 '^summary:' $$d/cg.base.$$t.out | awk '{print $$2}'); \
	    echo "bench-engine: $$name: instructions per bk_engine_step (callgrind) $$(( (ie - ib) / frames )) over $$frames frames$$goal"; \
	  done

# The commands of the bench's kick and stand runs on every build, as hex floats, compared
# with those of the commit before a change meant to be bit-identical:
#   make bench-engine-dump > before.txt ... (change) ... make bench-engine-dump | diff before.txt -
bench-engine-dump: $(BENCH_ENGINE) $(BUILD)/bench/bench_engine_nao-v6 $(BUILD)/bench/bench_engine_nao-v5 $(BENCH_ENGINE_FIXED_BIN)
	@for b in $(BENCH_ENGINE) $(BUILD)/bench/bench_engine_nao-v6 $(BUILD)/bench/bench_engine_nao-v5 $(BENCH_ENGINE_FIXED_BIN); do \
	  $$b --dump | sed "s|^|$$(basename $$(dirname $$(dirname $$b)))/$$(basename $$b) |"; done

# make check runs the bench's kick once, untimed (it broke unseen when the planner's region
# moved and its ball was refused): the figures stay in make bench.
check-bench-engine: $(BENCH_ENGINE) $(BUILD)/bench/bench_plan_host
	@out=$$($(BENCH_ENGINE) --count 1) && echo "check-bench-engine: the bench kick runs ($$out)"
	@a=$$($(BUILD)/bench/bench_plan_host --case -8 4) && b=$$($(BUILD)/bench/bench_plan_host --case 90 0) && \
	  echo "check-bench-engine: bench-plan's cases plan ($$a at -8 deg forward-left, $$b at 90 deg)"

FEET_REPORT := $(BUILD)/bench/feet_clearance
$(FEET_REPORT): bench/feet_clearance.c $(UNIT_HELPERS) $(ENGINE_HDR) $(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) $(CFLAGS_host) $< $(UNIT_HELPERS) $(BUILD)/host/libbezkick_loader.a \
		$(BUILD)/host/libbezkick.a $(TEST_LIBS) -o $@
report-feet: $(FEET_REPORT)
	@$(FEET_REPORT)
# The rule over the shipped motions (docs/engine.md "Safety" 3): every kick of every
# direction's region (centre and corners, both feet, -90..+90 deg) keeps the swing sole above
# the floor, and the feet apart but in the families tests/data/feet_known_touching.txt lists
# (no deeper than listed there): the planner's check of the motion it picks every 5 deg
# (bezkick-motion feet --motion kick, its lines per kick read here), then the engine's
# commanded joints with the balancers off (touch) and off and on (floor) at 16 directions
# (bench/feet_clearance --check). In make check (about 2 s).
FEET_KNOWN := tests/data/feet_known_touching.txt
check-feet: $(FEET_REPORT) $(BIN)/bezkick-motion $(FEET_KNOWN)
	@$(BIN)/bezkick-motion feet --motion kick > $(BUILD)/check-feet.txt; r=$$?; tail -n 1 $(BUILD)/check-feet.txt; \
	  test $$r -le 1 || { echo "check-feet: bezkick-motion feet failed ($$r)" >&2; exit 1; }; \
	  awk 'NR == FNR { if ($$1 !~ /^#/ && NF >= 2) known[$$1] = $$2; next } \
	       / below the floor by / { print "check-feet: below the floor: " $$0; bad = 1 } \
	       / touch by / { for (i = 1; i < NF; ++i) if ($$i == "by") { d = $$(i + 1) + 0; break } \
	                     if (d > known[$$1] + 0.05) { print "check-feet: " $$0 " (known up to " known[$$1] + 0 " mm)"; bad = 1 } } \
	       END { exit bad }' $(FEET_KNOWN) $(BUILD)/check-feet.txt || \
	  { echo "check-feet: region kicks beyond the feet rule ($(FEET_KNOWN); bezkick-motion feet --motion kick lists them)" >&2; exit 1; }
	@$(FEET_REPORT) --check | grep -E "check-feet|worst"

# make bench-plan: what a kick request costs the 50 Hz frame it arrives in (bezkickd plans in
# bk_engine_start, also for every mid-kick update; bench/bench_plan.c): per family the median
# and max host time of one start over -90..+90 deg x the region's centre and corners; then the
# instructions of every one of those starts under callgrind (tools/bench_plan_scan.py: per
# family median and max, and the slowest case by count, which the machine's load does not
# move), and that case's instructions on the host and the Nao builds (the same case without the
# start subtracted), with the Nao glibc dispatch of bench-engine. About a minute.
BENCH_PLAN_SRC := bench/bench_plan.c tests/unit/support/bk_test_kicks.c
$(BUILD)/bench/bench_plan_%: $(BENCH_PLAN_SRC) $(ENGINE_HDR) $(BUILD)/%/libbezkick_loader.a $(BUILD)/%/libbezkick.a | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Wshadow -Werror -D_POSIX_C_SOURCE=200809L $(CFLAGS_$*) \
		-I$(ENGINE_DIR) -I$(LOADER_DIR) -Itests/unit/support $(BENCH_PLAN_SRC) \
		$(BUILD)/$*/libbezkick_loader.a $(BUILD)/$*/libbezkick.a $(LDFLAGS_$*) -lcjson -lm -o $@
# The planner on the fixed engine (Q16.16), for bench-plan-dump.
BENCH_PLAN_FIXED := $(BUILD)/fixed/bench/bench_plan
$(BENCH_PLAN_FIXED): $(BENCH_PLAN_SRC) $(ENGINE_HDR) $(BUILD)/fixed/libbezkick_loader.a $(BUILD)/fixed/libbezkick.a | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Wshadow -Werror -D_POSIX_C_SOURCE=200809L $(CFLAGS_fixed) \
		-I$(ENGINE_DIR) -I$(LOADER_DIR) -Itests/unit/support $(BENCH_PLAN_SRC) \
		$(BUILD)/fixed/libbezkick_loader.a $(BUILD)/fixed/libbezkick.a $(FIXED_LIBS) -lcjson -lm -o $@
# Every output of the planner (bench_plan --dump: the region and the points of every degree,
# both feet, two distances, seven balls) on the host, V5 (32-bit) and fixed builds, raw hex,
# compared with the commit before a change meant to be byte-identical:
#   make bench-plan-dump > before.txt ... (change) ... make bench-plan-dump | diff before.txt -
bench-plan-dump: $(BUILD)/bench/bench_plan_host $(BUILD)/bench/bench_plan_nao-v5 $(BENCH_PLAN_FIXED)
	@for b in $(BUILD)/bench/bench_plan_host $(BUILD)/bench/bench_plan_nao-v5 $(BENCH_PLAN_FIXED); do \
	  $$b --dump | sed "s|^|$$(basename $$(dirname $$(dirname $$b)))/$$(basename $$b) |"; done
bench-plan: $(BUILD)/bench/bench_plan_host $(BUILD)/bench/bench_plan_nao-v6 $(BUILD)/bench/bench_plan_nao-v5
	@$(BUILD)/bench/bench_plan_host --time | grep -v '^worst:'
	@set -e; d=$(BUILD)/bench/plan-scan; rm -rf $$d; mkdir -p $$d; \
	  valgrind --tool=callgrind --dump-before=bk_engine_start --dump-after=bk_engine_start \
	    --callgrind-out-file=$$d/cg.out $(BUILD)/bench/bench_plan_host --all >$$d/cases.txt 2>$$d/cg.log; \
	  $(PYTHON) tools/bench_plan_scan.py $$d | tee $(BUILD)/bench/plan.txt | grep -v '^worst:'
	@set -e; d=$(BUILD)/bench; set -- $$(awk '/^worst:/ { print $$2, $$3 }' $$d/plan.txt); \
	  for v in host nao-v6 nao-v5; do \
	    tun="$(NAO_GLIBC_TUNABLES)"; test $$v != host || tun=""; b=$$d/bench_plan_$$v; \
	    env GLIBC_TUNABLES="$$tun" valgrind --tool=callgrind --callgrind-out-file=$$d/cg.plan.$$v.out $$b --case $$1 $$2 >/dev/null 2>$$d/cg.plan.$$v.log; \
	    env GLIBC_TUNABLES="$$tun" valgrind --tool=callgrind --callgrind-out-file=$$d/cg.planbase.$$v.out $$b --case $$1 $$2 --baseline >/dev/null 2>$$d/cg.planbase.$$v.log; \
	    ie=$$(grep -m1 '^summary:' $$d/cg.plan.$$v.out | awk '{print $$2}'); \
	    ib=$$(grep -m1 '^summary:' $$d/cg.planbase.$$v.out | awk '{print $$2}'); \
	    echo "bench-plan: $$v: instructions of the slowest start ($$($$b --case $$1 $$2) at $$1 deg, ball $$2; callgrind) $$((ie - ib))"; \
	  done

ALL_TARGETS += $(BENCH_ENGINE)
BENCH_TARGETS += bench-engine bench-plan
CHECK_TARGETS += check-bench-engine check-feet
CHECK_BUILD += $(BENCH_ENGINE) $(BUILD)/bench/bench_plan_host $(FEET_REPORT)
.PHONY: golden-engine bench-engine bench-plan bench-plan-dump bench-engine-dump check-bench-engine report-feet check-feet

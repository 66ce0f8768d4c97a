# mk/engine.mk - the engine part (Algorithm 1, balancers): golden trace and benchmark.
#   make golden-engine   regenerate tests/golden/kick_forward_engine.csv from the host build
#                        (after an intended change; commit it with the reason)
#   make bench-engine    cost of bk_engine_step over the forward kick: median / p99 ns per
#                        frame, instructions per frame (callgrind, baseline subtracted),
#                        sizeof(bk_engine)

golden-engine: $(BUILD)/host/tests/test_engine_golden
	BK_GOLDEN_UPDATE=1 $(BUILD)/host/tests/test_engine_golden

BENCH_ENGINE := $(BUILD)/bench/bench_engine
$(BENCH_ENGINE): bench/bench_engine.c $(ENGINE_HDR) $(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Wshadow -Werror -D_POSIX_C_SOURCE=200809L $(CFLAGS_host) \
		-I$(ENGINE_DIR) -I$(LOADER_DIR) $< $(BUILD)/host/libbezkick_loader.a \
		$(BUILD)/host/libbezkick.a -lcjson -lm -o $@

# callgrind counts instructions exactly (deterministic); the bench runs the kick once with
# stepping and once without (the baseline: loading, set-up, the sensor loop) and the
# difference divided by the frame count is the engine's cost per frame.
bench-engine: $(BENCH_ENGINE)
	@$(BENCH_ENGINE) --time
	@set -e; d=$(BUILD)/bench; \
	  valgrind --tool=callgrind --callgrind-out-file=$$d/cg.engine.out $(BENCH_ENGINE) --count 1 >/dev/null 2>$$d/cg.engine.log; \
	  valgrind --tool=callgrind --callgrind-out-file=$$d/cg.base.out $(BENCH_ENGINE) --count 0 >/dev/null 2>$$d/cg.base.log; \
	  frames=$$($(BENCH_ENGINE) --frames); \
	  ie=$$(grep -m1 '^summary:' $$d/cg.engine.out | awk '{print $$2}'); \
	  ib=$$(grep -m1 '^summary:' $$d/cg.base.out | awk '{print $$2}'); \
	  echo "bench-engine: instructions per frame (callgrind) $$(( (ie - ib) / frames )) over $$frames frames (aim < 50000)"

ALL_TARGETS += $(BENCH_ENGINE)
BENCH_TARGETS += bench-engine
.PHONY: golden-engine bench-engine

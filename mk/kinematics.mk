# mk/kinematics.mk - the kinematics part: FK/IK/COM oracle check and the kinematics bench.
#   make check-kinematics-oracle  the engine's FK (sole and hand points, COM, total mass) against
#                                 tests/oracle/fk_oracle.py, which reads the URDF itself, for
#                                 500 random joint vectors: agree within 0.01 mm; and the same
#                                 check against the V3.3 table must fail (the check can fail).
#   make bench-kinematics         FK+COM and both-legs IK: median / p99 ns per call and
#                                 callgrind instructions per call, as markdown table rows.
# The unit tests (tests/unit/test_kinematics*.c) are built and run by the top Makefile.

KIN_FK_DUMP := $(BIN)/bk_fk_dump
KIN_BENCH := $(BIN)/bench_kinematics
KIN_URDF := sim_host/models/source/naoV50.urdf
KIN_PROG_WARN := -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Werror -D_POSIX_C_SOURCE=200809L

$(KIN_FK_DUMP): tests/oracle/fk_dump.c $(ENGINE_HDR) $(BUILD)/host/libbezkick.a | $(BIN) $(DEPS_STAMP)
	$(CC) $(KIN_PROG_WARN) $(CFLAGS_host) -I$(ENGINE_DIR) $< $(BUILD)/host/libbezkick.a -lm -o $@

$(KIN_BENCH): bench/bench_kinematics.c $(ENGINE_HDR) $(BUILD)/host/libbezkick.a | $(BIN) $(DEPS_STAMP)
	$(CC) $(KIN_PROG_WARN) -O2 -g $(FP) -I$(ENGINE_DIR) $< $(BUILD)/host/libbezkick.a -lm -o $@

check-kinematics-oracle: $(KIN_FK_DUMP) | $(DEPS_STAMP)
	$(PYTHON) tests/oracle/fk_oracle.py $(KIN_URDF) $(KIN_FK_DUMP) --n 500
	@if $(PYTHON) tests/oracle/fk_oracle.py $(KIN_URDF) $(KIN_FK_DUMP) --n 20 --engine-model nao_v33 >/dev/null 2>&1; then \
	  echo "check-kinematics-oracle: the oracle accepted the V3.3 table against the V5 URDF" >&2; exit 1; \
	else echo "check-kinematics-oracle: self-test ok (V3.3 table against the V5 URDF rejected)"; fi

# Instructions per call: callgrind's total Ir for N calls minus a run with 0 calls, over N.
KIN_BENCH_CG_CALLS := 2000
bench-kinematics: $(KIN_BENCH)
	@set -e; d=$(BUILD)/bench-kinematics; mkdir -p $$d; ir=""; \
	for fn in fk_com leg_ik; do \
	  for n in 0 $(KIN_BENCH_CG_CALLS); do \
	    valgrind --tool=callgrind --callgrind-out-file=$$d/cg.$$fn.$$n.out $(KIN_BENCH) calls $$fn $$n >/dev/null 2>$$d/cg.$$fn.$$n.log; \
	  done; \
	  ir0=$$(sed -n 's/^summary: //p' $$d/cg.$$fn.0.out); ir1=$$(sed -n 's/^summary: //p' $$d/cg.$$fn.$(KIN_BENCH_CG_CALLS).out); \
	  ir="$$ir $$(( (ir1 - ir0) / $(KIN_BENCH_CG_CALLS) ))"; \
	done; \
	$(KIN_BENCH) table $$ir

ALL_TARGETS += $(KIN_FK_DUMP) $(KIN_BENCH)
CHECK_TARGETS += check-kinematics-oracle
CHECK_BUILD += $(KIN_FK_DUMP)
BENCH_TARGETS += bench-kinematics
# Leg IK on 10^6 random reachable poses (the unit test runs 10^5): kicking foot <= 1 mrad.
check-ik-robust: $(BUILD)/host/tests/test_kinematics_ik
	BK_IK_SAMPLES=1000000 $(BUILD)/host/tests/test_kinematics_ik
.PHONY: check-kinematics-oracle bench-kinematics check-ik-robust

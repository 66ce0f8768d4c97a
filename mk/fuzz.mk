# mk/fuzz.mk - libFuzzer harnesses (fuzz/), the loader's mutation table, and their checks.
# Owner: runtime (issue 13).
#
#   make fuzz [FUZZ_SECONDS=60] [FUZZ_JOBS=1]   each harness for FUZZ_SECONDS; prints executions,
#                                coverage (edges), features and crashes per harness
#   make check-fuzz              (in make check) replay the committed corpus and the regression
#                                inputs, then a FUZZ_SMOKE_SECONDS run of each harness
# Harnesses are built with clang (Debian's, libclang-rt-14-dev), -fsanitize=fuzzer,address,
# undefined, no recovery: any UB or memory error is a crash. They run from the repository
# root (they load motions/). Found corpus goes to build/fuzz/corpus/<name> (seeded from
# fuzz/corpus/<name>); crash inputs to build/fuzz/crashes/<name>: move a fixed one into
# fuzz/regressions/<name>/ and it is replayed by make check.

# ---------------------------------------------------------------------------- mutation table
# tests/data/motion_mutations.py applies its table to motions/kick_forward.json: the malformed
# cases (with their expected messages) for tests/unit/test_loader.c and the loader's fuzz seeds.
MUTATION_STAMP := build/bad_motions/.stamp
$(MUTATION_STAMP): tests/data/motion_mutations.py motions/kick_forward.json | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(PYTHON) tests/data/motion_mutations.py --out build/bad_motions --good build/good_motions
	@touch $@
check-unit-asan check-unit-32: $(MUTATION_STAMP)

# ---------------------------------------------------------------------------- fuzzing
FUZZ_CC := clang
FUZZ_NAMES := loader packet request engine
FUZZ_DIR := fuzz
FUZZ_BUILD := $(BUILD)/fuzz
FUZZ_SECONDS ?= 60
FUZZ_SMOKE_SECONDS ?= 8
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_CFLAGS := -std=gnu99 -O1 -g $(FP) $(FUZZ_SAN) -fsanitize=fuzzer-no-link -D_POSIX_C_SOURCE=200809L
# This file is read before mk/runtime.mk (sorted include): the paths of the runtime and the
# bus are spelled out here rather than taken from its variables.
FUZZ_GEN := $(BUILD)/gen
FUZZ_GEN_STAMPS := $(FUZZ_GEN)/lcm/.stamp $(FUZZ_GEN)/bus/.stamp $(FUZZ_GEN)/dds/.stamp
FUZZ_INC := -I$(ENGINE_DIR) -I$(LOADER_DIR) -Ifirmware/runtime -Ilcmtypes/bus -I$(FUZZ_GEN)/lcm \
	-I$(FUZZ_GEN)/bus -I$(FUZZ_GEN)/dds -I$(FUZZ_DIR)
# Everything the harnesses reach, compiled with coverage and the sanitizers.
FUZZ_SRC := $(ENGINE_SRC) $(LOADER_SRC) $(sort $(wildcard lcmtypes/bus/*.c)) \
	$(filter-out firmware/runtime/bezkickd.c firmware/runtime/bezkick_kick.c,$(sort $(wildcard firmware/runtime/*.c)))
# The bus's types (mk/runtime.mk's LCM_TYPES): lcmtypes/lola_status_t.lcm is bezkick-lola's own.
FUZZ_LCM_TYPES := $(filter-out lcmtypes/lola_status_t.lcm,$(sort $(wildcard lcmtypes/*.lcm)))
FUZZ_GEN_SRC := $(patsubst lcmtypes/%.lcm,$(FUZZ_GEN)/lcm/bezkick_%.c,$(FUZZ_LCM_TYPES)) \
	$(FUZZ_GEN)/bus/bk_bus_fields.c $(FUZZ_GEN)/dds/bezkick.c $(FUZZ_GEN)/dds/bk_bus_dds_conv.c
FUZZ_OBJ := $(patsubst %.c,$(FUZZ_BUILD)/obj/%.o,$(FUZZ_SRC)) \
	$(patsubst $(FUZZ_GEN)/%.c,$(FUZZ_BUILD)/obj/gen/%.o,$(FUZZ_GEN_SRC))
FUZZ_BINS := $(addprefix $(FUZZ_BUILD)/fuzz_,$(FUZZ_NAMES))

$(FUZZ_BUILD)/obj/%.o: %.c $(ENGINE_HDR) $(wildcard firmware/runtime/*.h lcmtypes/bus/*.h) | $(FUZZ_GEN_STAMPS) $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(FUZZ_INC) -c $< -o $@
$(FUZZ_BUILD)/obj/gen/%.o: $(FUZZ_GEN)/%.c | $(FUZZ_GEN_STAMPS)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -w $(FUZZ_INC) -c $< -o $@
$(FUZZ_BUILD)/fuzz_%: $(FUZZ_DIR)/fuzz_%.c $(FUZZ_DIR)/fuzz_common.h $(FUZZ_OBJ)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer $(FUZZ_INC) $< $(FUZZ_OBJ) -llcm -lddsc -lpthread -lcjson -lm -o $@

fuzz-build: $(FUZZ_BINS)

# The seeds of packet / request / engine (committed in fuzz/corpus; regenerate after a
# change of the wire contract).
$(FUZZ_BUILD)/make_seeds: $(FUZZ_DIR)/make_seeds.c | $(FUZZ_GEN_STAMPS)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -I$(FUZZ_GEN)/lcm -c $< -o $@.o
	$(CC) -w $@.o $(patsubst lcmtypes/%.lcm,$(FUZZ_GEN)/lcm/bezkick_%.c,$(FUZZ_LCM_TYPES)) -llcm -o $@
fuzz-seeds: $(FUZZ_BUILD)/make_seeds
	mkdir -p $(addprefix $(FUZZ_DIR)/corpus/,packet request engine)
	$< $(FUZZ_DIR)/corpus

# The seeds of the loader: the shipped motions, the mutation table's cases and the limits.
FUZZ_ENV := ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:symbolize=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fuzz: $(FUZZ_BINS) $(MUTATION_STAMP)
	@BUILD=$(BUILD) FUZZ_SECONDS=$(FUZZ_SECONDS) $(FUZZ_ENV) tools/fuzz-run.sh run $(FUZZ_NAMES)

check-fuzz: $(FUZZ_BINS) $(MUTATION_STAMP)
	@BUILD=$(BUILD) FUZZ_SECONDS=$(FUZZ_SMOKE_SECONDS) $(FUZZ_ENV) tools/fuzz-run.sh check $(FUZZ_NAMES)
CHECK_TARGETS += check-fuzz
CHECK_BUILD += $(FUZZ_BINS) $(MUTATION_STAMP)
.PHONY: fuzz fuzz-build fuzz-seeds check-fuzz
# The objects are made by a pattern chain: keep them (make would delete them as intermediates
# and rebuild them for every check).
.SECONDARY: $(FUZZ_OBJ)

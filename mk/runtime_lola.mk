# mk/runtime_lola.mk - bezkick-lola, the bridge between LoLA (Nao V6) and bezkickd, and its tests.
# Owner: robot bridge (issue 14). docs/robot.md.
#
#   build/bin/bezkick-lola            host
#   build/asan/bin/bezkick-lola       ASan + UBSan (the conformance tests run this one)
#   build/nao-v6/bin/bezkick-lola     Nao V6 (make nao; msgpack-c linked statically)
# Named to sort after mk/runtime.mk, whose variables it uses. Needs mk/runtime.mk (BUS_*, RT_*) and the engine library (robot model: joint limits, speeds).

LOLA_DIR := firmware/lola
LOLA_SRC := $(sort $(wildcard $(LOLA_DIR)/*.c))
LOLA_LIB_SRC := $(filter-out $(LOLA_DIR)/bezkick_lola.c,$(LOLA_SRC))
LOLA_HDR := $(wildcard $(LOLA_DIR)/*.h)
LOLA_GEN_DIR := $(GEN)/lola
LOLA_GEN_STAMP := $(LOLA_GEN_DIR)/.stamp
LOLA_WARN := -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Werror -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE
LOLA_INC := -I$(LOLA_DIR) -I$(LOLA_GEN_DIR) $(BUS_INC) -I$(RT_DIR) -I$(ENGINE_DIR)
# msgpack-c: the shared library on the host, the static one for the robot (nothing to copy).
LOLA_MSGPACK_host := -lmsgpackc
LOLA_MSGPACK_asan := -lmsgpackc
LOLA_MSGPACK_nao-v6 := -l:libmsgpackc.a
# The bus each variant's bridge links: both transports on the host and in tests; LCM only on
# the V6 (firmware/lola/nodds: no libddsc, libstdc++ or iceoryx in the bridge's process).
LOLA_BUS_LIB_host = $(BUILD)/host/libbezkick_bus.a
LOLA_BUS_LIB_asan = $(BUILD)/asan/libbezkick_bus.a
LOLA_BUS_LIB_nao-v6 = $(BUILD)/nao-v6/libbezkick_bus_lcm.a
LOLA_BUS_LIBS_host = $(BUS_LIBS)
LOLA_BUS_LIBS_asan = $(BUS_LIBS)
LOLA_BUS_LIBS_nao-v6 = -llcm -lpthread
$(BUILD)/nao-v6/bus/bk_bus_no_dds.o: $(LOLA_DIR)/nodds/bk_bus_no_dds.c $(BUS_HDR) | $(BUS_GEN)
	@mkdir -p $(@D)
	$(CC) $(BUS_WARN) $(CFLAGS_nao-v6) $(BUS_INC) -c $< -o $@
$(BUILD)/nao-v6/libbezkick_bus_lcm.a: $(patsubst $(BUS_DIR)/%.c,$(BUILD)/nao-v6/bus/%.o,$(filter-out $(BUS_DIR)/bk_bus_dds.c,$(BUS_SRC))) \
	  $(patsubst $(GEN)/%.c,$(BUILD)/nao-v6/bus/gen/%.o,$(LCM_GEN_C) $(BUS_GEN_DIR)/bk_bus_fields.c) \
	  $(BUILD)/nao-v6/bus/bk_bus_no_dds.o
	@rm -f $@
	$(AR) rcs $@ $^

$(LOLA_GEN_STAMP): lcmtypes/lola_status_t.lcm | $(DEPS_STAMP)
	@mkdir -p $(@D)
	lcm-gen -c --c-cpath $(@D) --c-hpath $(@D) $<
	@touch $@

define lola_rules
$(BUILD)/$(1)/lola/%.o: $(LOLA_DIR)/%.c $(LOLA_HDR) $(BUS_HDR) $(ENGINE_HDR) | $(BUS_GEN) $(LOLA_GEN_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $$(LOLA_WARN) $$(CFLAGS_$(1)) $$(LOLA_INC) -c $$< -o $$@
$(BUILD)/$(1)/lola/gen/bezkick_lola_status_t.o: $(LOLA_GEN_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $$(GEN_CFLAGS) $$(CFLAGS_$(1)) -I$(LOLA_GEN_DIR) -c $(LOLA_GEN_DIR)/bezkick_lola_status_t.c -o $$@
$(BUILD)/$(1)/libbezkick_lola.a: $(patsubst $(LOLA_DIR)/%.c,$(BUILD)/$(1)/lola/%.o,$(LOLA_LIB_SRC)) \
	  $(BUILD)/$(1)/lola/gen/bezkick_lola_status_t.o
	@rm -f $$@
	$$(AR) rcs $$@ $$^
$(BUILD)/$(1)/bin/bezkick-lola: $(BUILD)/$(1)/lola/bezkick_lola.o $(BUILD)/$(1)/libbezkick_lola.a \
	  $(BUILD)/$(1)/libbezkick_runtime.a $(BUILD)/$(1)/libbezkick.a $$(LOLA_BUS_LIB_$(1))
	@mkdir -p $$(@D)
	$$(CC) $$^ $$(LDFLAGS_$(1)) $$(LOLA_MSGPACK_$(1)) $$(LOLA_BUS_LIBS_$(1)) -lm -o $$@
endef
$(foreach v,host asan nao-v6,$(eval $(call lola_rules,$(v))))

$(BIN)/bezkick-lola: $(BUILD)/host/bin/bezkick-lola | $(BIN)
	cp $< $@.tmp && mv -f $@.tmp $@
ALL_TARGETS += $(BIN)/bezkick-lola
nao: $(BUILD)/nao-v6/bin/bezkick-lola
.PHONY: lola
lola: $(BIN)/bezkick-lola

# ---------------------------------------------------------------------------- tests
# LoLA conformance: a C test peer (LoLA server + scripted firmware on LCM) against the ASan
# bridge, in a private network namespace.
LOLA_TEST_DIR := tests/lola
$(BUILD)/asan/lola-tests/test_lola_conformance: $(LOLA_TEST_DIR)/test_lola_conformance.c \
	  $(BUILD)/asan/libbezkick_lola.a $(BUILD)/asan/libbezkick_bus.a $(BUILD)/asan/libbezkick.a | $(LOLA_GEN_STAMP)
	@mkdir -p $(@D)
	$(CC) $(RT_CFLAGS) -D_DEFAULT_SOURCE $(CFLAGS_asan) -I$(LOLA_GEN_DIR) $< $(BUILD)/asan/libbezkick_lola.a \
	  $(BUILD)/asan/libbezkick_bus.a $(BUILD)/asan/libbezkick.a $(LDFLAGS_asan) -lmsgpackc $(BUS_LIBS) \
	  -lcmocka -lcjson -lm -o $@

check-lola-conformance: $(BUILD)/asan/lola-tests/test_lola_conformance $(BUILD)/asan/bin/bezkick-lola
	tools/netns-run.sh env $(RT_ASAN_ENV) BEZKICK_LOLA=$(BUILD)/asan/bin/bezkick-lola $<
CHECK_TARGETS += check-lola-conformance
CHECK_BUILD += $(BUILD)/asan/lola-tests/test_lola_conformance $(BUILD)/asan/bin/bezkick-lola
.PHONY: check-lola-conformance

# SIL through the bridge: a lockstep kick and pendulum; the sit-down in real time (bezkickd
# killed on one leg and standing, the bus lost); a busy --lola-socket. tests/lola/lola_sil_check.py.
LOLA_SIL_BINS := $(BIN)/bezkickd $(BIN)/bezkick-lola $(BIN)/nao_sim
check-lola-sil: $(LOLA_SIL_BINS) | $(DEPS_STAMP)
	$(PYTHON) tests/lola/lola_sil_check.py kick
	$(PYTHON) tests/lola/lola_sil_check.py silence
	$(PYTHON) tests/lola/lola_sil_check.py busy
CHECK_TARGETS += check-lola-sil
CHECK_BUILD += $(LOLA_SIL_BINS)

# Bridge vs direct over seeds, and the engine at 83 Hz (not in make check: about 2 minutes).
lola-compare: $(LOLA_SIL_BINS) | $(DEPS_STAMP)
	$(PYTHON) tools/lola_sil.py compare $(if $(SEEDS),--seeds $(SEEDS))
.PHONY: check-lola-sil lola-compare
# bezkick-lola takes part in the command-line consistency test (tests/runtime/cli_test.sh).
check-cli: $(BIN)/bezkick-lola

# Everything a V6 needs in one directory (docs/robot.md "What to copy"): the programs, every
# library they load with the C library and its loader (the programs name it as their ELF
# interpreter), motions, units, robot configs.
NAO_BUNDLE_BINS := $(BUILD)/nao-v6/bin/bezkickd $(BUILD)/nao-v6/bin/bezkick-lola $(BUILD)/nao-v6/bin/bezkick-kick
nao-bundle: $(NAO_BUNDLE_BINS)
	BUILD=$(BUILD) tools/nao-bundle.sh $(BUILD)/nao-v6/bundle
# The bundle in a root file system that holds only it: each program runs (--version, --help),
# then a LoLA SIL kick through the chrooted bezkickd and bezkick-lola (tests/lola/bundle_chroot_test.sh).
check-nao-bundle: nao-bundle $(BIN)/nao_sim
	tools/netns-run.sh tests/lola/bundle_chroot_test.sh $(BUILD)/nao-v6/bundle $(BIN)/nao_sim
CHECK_TARGETS += check-nao-bundle
CHECK_BUILD += $(NAO_BUNDLE_BINS)
.PHONY: nao-bundle check-nao-bundle

# mk/runtime.mk - the transport library (lcmtypes/bus), bezkickd, bezkick-kick, their tests
# and the latency bench. Owner: runtime.
#
# For other parts (mk/sim.mk): link $(BUS_LIB) with $(BUS_LIBS); compile with $(BUS_CFLAGS);
# make objects that include bk_bus.h depend (order-only) on $(BUS_GEN) so the lcm-gen headers
# exist first.

GEN := $(BUILD)/gen
# Every message of lcmtypes/ (lcm-python, ros2-msgs); the bus (both transports, bezkickd) carries
# all but lola_status_t, which only bezkick-lola publishes, on LCM (mk/runtime_lola.mk).
LCM_ALL_TYPES := $(sort $(wildcard lcmtypes/*.lcm))
LCM_TYPES := $(filter-out lcmtypes/lola_status_t.lcm,$(LCM_ALL_TYPES))
LCM_GEN_DIR := $(GEN)/lcm
LCM_GEN_C := $(patsubst lcmtypes/%.lcm,$(LCM_GEN_DIR)/bezkick_%.c,$(LCM_TYPES))
LCM_GEN_STAMP := $(LCM_GEN_DIR)/.stamp
BUS_GEN_DIR := $(GEN)/bus
DDS_GEN_DIR := $(GEN)/dds
DDS_GEN_STAMP := $(DDS_GEN_DIR)/.stamp
BUS_FIELDS_STAMP := $(BUS_GEN_DIR)/.stamp
BUS_GEN := $(LCM_GEN_STAMP) $(BUS_FIELDS_STAMP) $(DDS_GEN_STAMP)

BUS_DIR := lcmtypes/bus
BUS_SRC := $(sort $(wildcard $(BUS_DIR)/*.c))
BUS_HDR := $(wildcard $(BUS_DIR)/*.h)
BUS_LIB := $(BUILD)/host/libbezkick_bus.a
BUS_CFLAGS := -I$(BUS_DIR) -I$(LCM_GEN_DIR)
BUS_LIBS := -llcm -lddsc -lpthread
BUS_WARN := -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Werror -D_POSIX_C_SOURCE=200809L
BUS_INC := -I$(BUS_DIR) -I$(LCM_GEN_DIR) -I$(BUS_GEN_DIR) -I$(DDS_GEN_DIR)
# lcm-gen's and idlc's output is compiled without warnings: it is not ours to fix (lcm-gen
# compares function and object pointers).
GEN_CFLAGS := -std=gnu99 -w

# lcm-gen: the four C types, regenerated when any .lcm changes.
$(LCM_GEN_STAMP): $(LCM_TYPES) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	lcm-gen -c --c-cpath $(@D) --c-hpath $(@D) $(LCM_TYPES)
	@touch $@
$(LCM_GEN_C): $(LCM_GEN_STAMP)

# tools/lcm2idl.py: the finite checks (both transports) and the DDS IDL + converters.
$(BUS_FIELDS_STAMP): $(LCM_TYPES) tools/lcm2idl.py | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(PYTHON) tools/lcm2idl.py $(LCM_TYPES) --fields-h $(@D)/bk_bus_fields.h --fields-c $(@D)/bk_bus_fields.c
	@touch $@
$(BUS_GEN_DIR)/bk_bus_fields.c: $(BUS_FIELDS_STAMP)

$(DDS_GEN_STAMP): $(LCM_TYPES) tools/lcm2idl.py mk/runtime.mk | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(PYTHON) tools/lcm2idl.py $(LCM_TYPES) --idl $(@D)/bezkick.idl --idl-header bezkick.h \
	  --conv-h $(@D)/bk_bus_dds_conv.h --conv-c $(@D)/bk_bus_dds_conv.c
	cd $(@D) && idlc -t bezkick.idl
	@touch $@
$(DDS_GEN_DIR)/bezkick.c $(DDS_GEN_DIR)/bk_bus_dds_conv.c: $(DDS_GEN_STAMP)

BUS_GEN_SRC := $(LCM_GEN_C) $(BUS_GEN_DIR)/bk_bus_fields.c $(DDS_GEN_DIR)/bezkick.c \
	$(DDS_GEN_DIR)/bk_bus_dds_conv.c

# One bus library per variant that links programs: host, asan (tests), nao-v6.
define bus_rules
$(BUILD)/$(1)/bus/%.o: $(BUS_DIR)/%.c $(BUS_HDR) | $(BUS_GEN)
	@mkdir -p $$(@D)
	$$(CC) $$(BUS_WARN) $$(CFLAGS_$(1)) $$(BUS_INC) -c $$< -o $$@
$(BUILD)/$(1)/bus/gen/%.o: $(GEN)/%.c | $(BUS_GEN)
	@mkdir -p $$(@D)
	$$(CC) $$(GEN_CFLAGS) $$(CFLAGS_$(1)) $$(BUS_INC) -c $$< -o $$@
# ours (tools/lcm2idl.py output) is held to the warning flags
$(BUILD)/$(1)/bus/gen/bus/%.o $(BUILD)/$(1)/bus/gen/dds/bk_bus_dds_conv.o: GEN_CFLAGS = $$(BUS_WARN)
$(BUILD)/$(1)/libbezkick_bus.a: $(patsubst $(BUS_DIR)/%.c,$(BUILD)/$(1)/bus/%.o,$(BUS_SRC)) \
	  $(patsubst $(GEN)/%.c,$(BUILD)/$(1)/bus/gen/%.o,$(BUS_GEN_SRC))
	@rm -f $$@
	$$(AR) rcs $$@ $$^
endef
$(foreach v,host asan nao-v6,$(eval $(call bus_rules,$(v))))

bus: $(BUS_LIB)
ALL_TARGETS += bus

# ---------------------------------------------------------------------------- bezkickd
# host: build/bin/bezkickd, bezkick-kick; nao-v6: build/nao-v6/bin/bezkickd (make nao);
# asan: build/asan/bin/bezkickd, used by the runtime tests.
RT_DIR := firmware/runtime
RT_LIB_SRC := $(filter-out $(RT_DIR)/bezkickd.c $(RT_DIR)/bezkick_kick.c,$(sort $(wildcard $(RT_DIR)/*.c)))
RT_HDR := $(wildcard $(RT_DIR)/*.h)
RT_WARN := -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Werror -D_POSIX_C_SOURCE=200809L
RT_INC := -I$(RT_DIR) $(BUS_INC) -I$(ENGINE_DIR) -I$(LOADER_DIR)

define rt_rules
$(BUILD)/$(1)/runtime/%.o: $(RT_DIR)/%.c $(RT_HDR) $(BUS_HDR) $(ENGINE_HDR) $(wildcard $(LOADER_DIR)/*.h) | $(BUS_GEN)
	@mkdir -p $$(@D)
	$$(CC) $$(RT_WARN) $$(CFLAGS_$(1)) $$(RT_INC) -c $$< -o $$@
$(BUILD)/$(1)/libbezkick_runtime.a: $(patsubst $(RT_DIR)/%.c,$(BUILD)/$(1)/runtime/%.o,$(RT_LIB_SRC))
	@rm -f $$@
	$$(AR) rcs $$@ $$^
$(BUILD)/$(1)/bin/bezkickd: $(BUILD)/$(1)/runtime/bezkickd.o $(BUILD)/$(1)/libbezkick_runtime.a \
	  $(BUILD)/$(1)/libbezkick_loader.a $(BUILD)/$(1)/libbezkick.a $(BUILD)/$(1)/libbezkick_bus.a
	@mkdir -p $$(@D)
	$$(CC) $$^ $$(LDFLAGS_$(1)) $$(BUS_LIBS) -lcjson -lm -o $$@
$(BUILD)/$(1)/bin/bezkick-kick: $(BUILD)/$(1)/runtime/bezkick_kick.o $(BUILD)/$(1)/libbezkick_loader.a \
	  $(BUILD)/$(1)/libbezkick.a $(BUILD)/$(1)/libbezkick_bus.a
	@mkdir -p $$(@D)
	$$(CC) $$^ $$(LDFLAGS_$(1)) $$(BUS_LIBS) -lcjson -lm -o $$@
endef
$(foreach v,host asan nao-v6,$(eval $(call rt_rules,$(v))))

# Copy, then rename: a running build/bin/bezkickd (someone's test) cannot be overwritten.
$(BIN)/bezkickd: $(BUILD)/host/bin/bezkickd | $(BIN)
	cp $< $@.tmp && mv -f $@.tmp $@
$(BIN)/bezkick-kick: $(BUILD)/host/bin/bezkick-kick | $(BIN)
	cp $< $@.tmp && mv -f $@.tmp $@
ALL_TARGETS += $(BIN)/bezkickd $(BIN)/bezkick-kick
nao: $(BUILD)/nao-v6/bin/bezkickd

# ---------------------------------------------------------------------------- runtime tests
# Each test program is built against the asan bus library; every run is wrapped in
# tools/netns-run.sh so no packet leaves the machine.
RT_TEST_DIR := tests/runtime
RT_CFLAGS := -std=c99 -Wall -Wextra -Wshadow -Werror -D_POSIX_C_SOURCE=200809L $(BUS_INC) \
	-I$(ENGINE_DIR) -I$(LOADER_DIR) -I$(RT_TEST_DIR)
RT_ASAN_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

$(BUILD)/asan/rt/test_bus: $(RT_TEST_DIR)/test_bus.c $(BUILD)/asan/libbezkick_bus.a
	@mkdir -p $(@D)
	$(CC) $(RT_CFLAGS) $(CFLAGS_asan) $< $(BUILD)/asan/libbezkick_bus.a $(LDFLAGS_asan) \
	  $(BUS_LIBS) -lcmocka -o $@

check-runtime-bus: $(BUILD)/asan/rt/test_bus
	tools/netns-run.sh env $(RT_ASAN_ENV) $<
CHECK_TARGETS += check-runtime-bus

# The sensor-stream policy and the overflow-free arithmetic, under ASan+UBSan (no recovery).
$(BUILD)/asan/rt/test_rt_stream: $(RT_TEST_DIR)/test_rt_stream.c $(BUILD)/asan/libbezkick_runtime.a
	@mkdir -p $(@D)
	$(CC) $(RT_CFLAGS) -I$(RT_DIR) $(CFLAGS_asan) $< $(BUILD)/asan/libbezkick_runtime.a $(LDFLAGS_asan) -lcmocka -o $@
check-runtime-stream: $(BUILD)/asan/rt/test_rt_stream
	env $(RT_ASAN_ENV) $<
CHECK_TARGETS += check-runtime-stream

# bezkickd's core without a network (LCM memq): restarts, NaN requests, sensor age (issue 22).
$(BUILD)/asan/rt/test_rt_daemon: $(RT_TEST_DIR)/test_rt_daemon.c $(BUILD)/asan/libbezkick_runtime.a \
	  $(BUILD)/asan/libbezkick_loader.a $(BUILD)/asan/libbezkick.a $(BUILD)/asan/libbezkick_bus.a
	@mkdir -p $(@D)
	$(CC) $(RT_CFLAGS) -I$(RT_DIR) $(CFLAGS_asan) $< $(BUILD)/asan/libbezkick_runtime.a \
	  $(BUILD)/asan/libbezkick_loader.a $(BUILD)/asan/libbezkick.a $(BUILD)/asan/libbezkick_bus.a \
	  $(LDFLAGS_asan) $(BUS_LIBS) -lcjson -lcmocka -lm -o $@
check-runtime-daemon: $(BUILD)/asan/rt/test_rt_daemon
	env $(RT_ASAN_ENV) $<
CHECK_TARGETS += check-runtime-daemon
# The latency statistics (issue 25: bounded cost, once-a-second summary), under ASan+UBSan.
$(BUILD)/asan/rt/test_rt_latency: $(RT_TEST_DIR)/test_rt_latency.c $(BUILD)/asan/libbezkick_runtime.a
	@mkdir -p $(@D)
	$(CC) $(RT_CFLAGS) -I$(RT_DIR) $(CFLAGS_asan) $< $(BUILD)/asan/libbezkick_runtime.a $(LDFLAGS_asan) -lcmocka -o $@
check-runtime-latency: $(BUILD)/asan/rt/test_rt_latency
	env $(RT_ASAN_ENV) $<
CHECK_TARGETS += check-runtime-latency
CHECK_BUILD += $(BUILD)/asan/rt/test_bus $(BUILD)/asan/rt/test_rt_stream $(BUILD)/asan/rt/test_rt_daemon \
	$(BUILD)/asan/rt/test_rt_latency

# --version, --help and refusal of unknown arguments for every program and tool.
check-cli: all
	@BUILD=$(BUILD) $(RT_TEST_DIR)/cli_test.sh
CHECK_TARGETS += check-cli

check-runtime-lcm2idl: | $(DEPS_STAMP)
	@BUILD=$(BUILD) PYTHON=$(PYTHON) $(RT_TEST_DIR)/test_lcm2idl.sh
CHECK_TARGETS += check-runtime-lcm2idl

# The scripted robot (with the offline engine) and the log comparer.
$(BUILD)/rt/rt_robot: $(RT_TEST_DIR)/rt_robot.c $(BUS_LIB) $(BUILD)/host/libbezkick_runtime.a $(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a
	@mkdir -p $(@D)
	$(CC) $(RT_CFLAGS) -I$(RT_DIR) $(CFLAGS_host) $< $(BUILD)/host/libbezkick_runtime.a $(BUS_LIB) $(BUILD)/host/libbezkick_loader.a \
	  $(BUILD)/host/libbezkick.a $(BUS_LIBS) -lcjson -lm -o $@
$(BUILD)/rt/rt_logcmp: $(RT_TEST_DIR)/rt_logcmp.c $(BUS_LIB)
	@mkdir -p $(@D)
	$(CC) $(RT_CFLAGS) $(CFLAGS_host) $< $(BUS_LIB) $(BUS_LIBS) -o $@

RT_SCENARIOS := lockstep watchdog garbage flood spoof spam dds log v6 reload fifo cli foreign-dds second restart robot-restart update ros2 pyclient
RT_TEST_DEPS := $(RT_TEST_DIR)/daemon_test.sh $(BUILD)/rt/rt_robot $(BUILD)/rt/rt_logcmp \
	$(BUILD)/host/bin/bezkickd $(BUILD)/asan/bin/bezkickd $(BUILD)/nao-v6/bin/bezkickd \
	$(BUILD)/host/bin/bezkick-kick
# The PyPI packages of the foreign-peer tests (a newer Cyclone DDS; rosbags for the ROS 2
# decode test): one venv, made outside the namespace (it needs PyPI); SKIP inside when PyPI is
# unreachable. Always re-checked (cheap when it exists).
PEER_VENV := $(BUILD)/venv/peer
PEER_PKGS := cyclonedds==11.0.1 rosbags==0.11.9 lcm==1.5.3
peer-venv: | $(DEPS_STAMP)
	@$(RT_TEST_DIR)/peer_venv.sh $(PEER_VENV) $(PEER_PKGS)
check-runtime-foreign-dds: peer-venv $(BIN)/nao_sim
check-runtime-second check-runtime-restart check-runtime-robot-restart check-runtime-update: $(BIN)/nao_sim
check-runtime-ros2: peer-venv $(BIN)/nao_sim $(BUILD)/rt/dds_capture $(ROS2_STAMP)

# The ROS 2 message package (generated like the IDL; build/gen/ros2/bezkick_msgs).
ROS2_DIR := $(GEN)/ros2/bezkick_msgs
ROS2_STAMP := $(ROS2_DIR)/.stamp
$(ROS2_STAMP): $(LCM_ALL_TYPES) tools/lcm2idl.py | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(PYTHON) tools/lcm2idl.py $(LCM_ALL_TYPES) --ros2 $(ROS2_DIR)
	@touch $@
ros2-msgs: $(ROS2_STAMP)
# lcm-gen's Python types (for tools/kick_client.py and other Python LCM clients).
LCM_PY_STAMP := $(GEN)/lcm-py/.stamp
$(LCM_PY_STAMP): $(LCM_ALL_TYPES) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	lcm-gen -p --ppath $(@D) $(LCM_ALL_TYPES)
	@touch $@
lcm-python: $(LCM_PY_STAMP)
ALL_TARGETS += lcm-python
check-runtime-pyclient: peer-venv $(BIN)/nao_sim $(LCM_PY_STAMP)
ALL_TARGETS += ros2-msgs
# Records the live CDR bytes of the four topics for the ROS 2 decode test.
$(BUILD)/rt/dds_capture: $(RT_TEST_DIR)/dds_capture.c $(DDS_GEN_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=gnu99 -Wall -Wextra -Werror -I$(DDS_GEN_DIR) -c $< -o $@.o
	$(CC) $(GEN_CFLAGS) -I$(DDS_GEN_DIR) $@.o $(DDS_GEN_DIR)/bezkick.c -lddsc -o $@
# Each scenario in its own network namespace.
$(addprefix check-runtime-,$(RT_SCENARIOS)): check-runtime-%: $(RT_TEST_DEPS)
	tools/netns-run.sh env $(RT_ASAN_ENV) BUILD=$(BUILD) $(RT_TEST_DIR)/daemon_test.sh $(subst -,_,$*)
CHECK_TARGETS += $(addprefix check-runtime-,$(RT_SCENARIOS))
CHECK_BUILD += $(BUILD)/rt/dds_capture peer-venv $(ROS2_STAMP)

.PHONY: ros2-msgs lcm-python peer-venv bus check-cli check-runtime-bus check-runtime-stream check-runtime-daemon check-runtime-latency check-runtime-lcm2idl $(addprefix check-runtime-,$(RT_SCENARIOS))

# The same fault through nao_sim's --fault and through an LCM proxy on the wire (issue 22):
# tests/runtime/fault_compare.sh, one target per mode.
FAULT_MODES := loss reorder accel delay loss20
$(BUILD)/rt/lcm_fault_proxy: $(RT_TEST_DIR)/lcm_fault_proxy.c $(BUS_LIB)
	@mkdir -p $(@D)
	$(CC) $(RT_CFLAGS) $(CFLAGS_host) $< $(BUS_LIB) $(BUS_LIBS) -o $@
$(addprefix check-fault-,$(FAULT_MODES)): check-fault-%: $(RT_TEST_DIR)/fault_compare.sh \
	  $(BUILD)/rt/lcm_fault_proxy $(BUILD)/host/bin/bezkickd $(BIN)/nao_sim
	tools/netns-run.sh env BUILD=$(BUILD) $(RT_TEST_DIR)/fault_compare.sh $*
CHECK_TARGETS += $(addprefix check-fault-,$(FAULT_MODES))
# 20 % loss through the proxy in real time, 10 kicks (~70 s): a measurement, not in make check.
fault-loss20-wire: $(RT_TEST_DIR)/fault_compare.sh $(BUILD)/rt/lcm_fault_proxy $(BUILD)/host/bin/bezkickd $(BIN)/nao_sim
	tools/netns-run.sh env BUILD=$(BUILD) $(RT_TEST_DIR)/fault_compare.sh loss20wire
.PHONY: $(addprefix check-fault-,$(FAULT_MODES)) fault-loss20-wire

# ---------------------------------------------------------------------------- bench
bench-latency: $(BUILD)/host/bin/bezkickd $(BUILD)/rt/rt_robot
	@tools/netns-run.sh env BUILD=$(BUILD) bench/bench_latency.sh
BENCH_TARGETS += bench-latency
.PHONY: bench-latency

# mk/runtime_v5.mk - the 32-bit (Nao V3-V5) bezkickd: LCM 1.3.1's C library built -m32 from
# Debian's source package, Cyclone DDS from Debian's i386 library, and the runtime tests against
# the 32-bit bezkickd. Owner: robot bridge (issue 14). Sorts after mk/runtime.mk, whose rules
# (bus_rules, rt_rules) it instantiates for nao-v5. docs/runtime.md "32-bit".
#
#   build/lcm32/                the source tarball (tools/fetch-lcm-source.sh), its tree, objects
#   build/lcm32/lib/liblcm.a    LCM -m32 -march=bonnell, static
#   build/nao-v5/bin/bezkickd   the V3-V5 firmware (make nao)
#
# Debian 12's liblcm1:i386 cannot be installed beside the amd64 LCM (no Multi-Arch: it would
# remove liblcm-dev), so LCM is built here; glib comes from libglib2.0-dev:i386 and DDS from
# libddsc0debian:i386 (both Multi-Arch: same), with the amd64 headers (same version).

LCM32 := $(BUILD)/lcm32
LCM32_TARBALL := $(LCM32)/lcm_1.3.1+repack1.orig.tar.gz
LCM32_SRC := $(LCM32)/lcm-1.3.1
LCM32_STAMP := $(LCM32_SRC)/.unpacked
# The sources of liblcm_la_SOURCES in lcm/Makefile.am.
LCM32_FILES := lcm lcm_udpm lcm_memq lcm_file lcm_tcpq eventlog ringbuffer udpm_util lcm_mpudpm \
	lcmtypes/channel_to_port_t lcmtypes/channel_port_map_update_t
LCM32_OBJ := $(patsubst %,$(LCM32)/obj/%.o,$(LCM32_FILES))
LCM32_LIB := $(LCM32)/lib/liblcm.a
GLIB32_CFLAGS = $(shell PKG_CONFIG_LIBDIR=/usr/lib/i386-linux-gnu/pkgconfig pkg-config --cflags glib-2.0)
DDSC32 := /usr/lib/i386-linux-gnu/libddsc.so.0

$(LCM32_TARBALL): tools/fetch-lcm-source.sh tools/lib/debian-src-apt.sh | $(DEPS_STAMP)
	tools/fetch-lcm-source.sh $@
$(LCM32_STAMP): $(LCM32_TARBALL)
	rm -rf $(LCM32_SRC)
	tar -xzf $< -C $(LCM32)
	@touch $@
$(LCM32)/obj/%.o: $(LCM32_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=gnu99 -w $(CFLAGS_nao-v5) $(GLIB32_CFLAGS) -I$(LCM32_SRC) -c $(LCM32_SRC)/lcm/$*.c -o $@
# liblcm.a plus a linker script liblcm.so that adds glib, so `-llcm` links the static library
# with its dependency; libddsc.so points at Debian's i386 library (no i386 dev package needed).
$(LCM32_LIB): $(LCM32_OBJ)
	@mkdir -p $(@D)
	@rm -f $@
	$(AR) rcs $@ $^
	printf 'GROUP ( %s -lglib-2.0 -lpthread )\n' "$(abspath $@)" > $(@D)/liblcm.so
	ln -sf $(DDSC32) $(@D)/libddsc.so
LDFLAGS_nao-v5 += -L$(LCM32)/lib

$(eval $(call bus_rules,nao-v5))
$(eval $(call rt_rules,nao-v5))
$(BUILD)/nao-v5/bin/bezkickd $(BUILD)/nao-v5/bin/bezkick-kick: $(LCM32_LIB)
nao: $(BUILD)/nao-v5/bin/bezkickd

# The runtime scenarios against the 32-bit bezkickd (tests/runtime/v5_test.sh: its commands
# against the 64-bit firmware's within 1e-3 rad, DDS = LCM bit for bit, garbage counters, CLI).
RT_V5_SCENARIOS := lockstep watchdog dds garbage cli
$(addprefix check-runtime-v5-,$(RT_V5_SCENARIOS)): check-runtime-v5-%: $(RT_TEST_DEPS) $(BUILD)/nao-v5/bin/bezkickd
	tools/netns-run.sh env BUILD=$(BUILD) $(RT_TEST_DIR)/v5_test.sh $*
check-runtime-v5: $(addprefix check-runtime-v5-,$(RT_V5_SCENARIOS))
	@echo "check-runtime-v5: the 32-bit bezkickd passed $(RT_V5_SCENARIOS)"
CHECK_TARGETS += check-runtime-v5
.PHONY: check-runtime-v5 $(addprefix check-runtime-v5-,$(RT_V5_SCENARIOS))

# mk/sim.mk - the MuJoCo sim host nao_sim (issue 6), its model and its tests. Owner: sim.
#
#   build/sim/libnaosim.a   physics core: model, servos, sensors, scenarios' measurements
#   build/bin/nao_sim       the simulated Nao on the bus (LCM or DDS through bk_bus)
#   build/sim/tests/        test programs (tests/sim/test_*.cpp)

SIM_DIR := sim_host
SIM_BUILD := $(BUILD)/sim
SIM_CXXFLAGS := -std=c++17 -O2 -g -Wall -Wextra -Wshadow -Werror -isystem /usr/include/eigen3 -I$(SIM_DIR)
SIM_LIBS := -lmujoco -lpthread
# The core knows no transport; nao_sim.cpp and sim_bus.cpp add the bus.
SIM_APP_SRC := $(SIM_DIR)/nao_sim.cpp $(SIM_DIR)/sim_bus.cpp $(SIM_DIR)/sim_lola.cpp $(SIM_DIR)/nao_replay.cpp
SIM_CORE_SRC := $(filter-out $(SIM_APP_SRC),$(sort $(wildcard $(SIM_DIR)/*.cpp)))
SIM_HDR := $(wildcard $(SIM_DIR)/*.hpp)
SIM_CORE_LIB := $(SIM_BUILD)/libnaosim.a
SIM_MODEL := $(SIM_DIR)/models/scene.xml

$(SIM_BUILD)/core/%.o: $(SIM_DIR)/%.cpp $(SIM_HDR) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) -c $< -o $@
$(SIM_CORE_LIB): $(patsubst $(SIM_DIR)/%.cpp,$(SIM_BUILD)/core/%.o,$(SIM_CORE_SRC))
	@rm -f $@
	$(AR) rcs $@ $^

# nao_sim needs the transport library of mk/runtime.mk (BUS_LIB, BUS_CFLAGS, BUS_LIBS, BUS_GEN).
$(SIM_BUILD)/app/%.o: $(SIM_DIR)/%.cpp $(SIM_HDR) $(wildcard lcmtypes/bus/*.h) | $(DEPS_STAMP) $(BUS_GEN)
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) $(BUS_CFLAGS) -c $< -o $@
$(BIN)/nao_sim: $(patsubst $(SIM_DIR)/%.cpp,$(SIM_BUILD)/app/%.o,$(filter-out %/nao_replay.cpp,$(SIM_APP_SRC))) $(SIM_CORE_LIB) $(BUS_LIB) | $(BIN)
	$(CXX) $^ $(SIM_LIBS) $(BUS_LIBS) -lmsgpackc -o $@
nao_sim: $(BIN)/nao_sim
ALL_TARGETS += nao_sim

# nao_replay: a recorded trace rendered offscreen (EGL) to PNG frames; no bus, no physics.
$(BIN)/nao_replay: $(SIM_BUILD)/app/nao_replay.o $(SIM_CORE_LIB) | $(BIN)
	$(CXX) $^ -lmujoco -lEGL -lpng -o $@
nao_replay: $(BIN)/nao_replay
ALL_TARGETS += nao_replay

# ---------------------------------------------------------------------------- model
# The committed MJCF must be exactly what tools/gen_mjcf.py makes of the URDF copy.
check-sim-mjcf: | $(DEPS_STAMP)
	@rm -rf $(SIM_BUILD)/mjcf && mkdir -p $(SIM_BUILD)/mjcf
	$(PYTHON) tools/gen_mjcf.py --out $(SIM_BUILD)/mjcf
	diff -u $(SIM_DIR)/models/nao_v5.xml $(SIM_BUILD)/mjcf/nao_v5.xml
	diff -u $(SIM_DIR)/models/scene.xml $(SIM_BUILD)/mjcf/scene.xml
	mujoco-compile $(SIM_MODEL) $(SIM_BUILD)/mjcf/scene.mjb
	@echo "check-sim-mjcf: committed model = generator output; mujoco-compile ok"
CHECK_TARGETS += check-sim-mjcf

# ---------------------------------------------------------------------------- tests
# Physics tests: one program per tests/sim/test_*.cpp, linked with the core (and, for the
# model-agreement test, the engine's host library). Run from the repository root.
SIM_TEST_SRC := $(sort $(wildcard tests/sim/test_*.cpp))
SIM_TEST_BINS := $(patsubst tests/sim/%.cpp,$(SIM_BUILD)/tests/%,$(SIM_TEST_SRC))
CHECK_BUILD += $(SIM_TEST_BINS) $(SIM_BUILD)/stand_responder
$(SIM_BUILD)/tests/%: tests/sim/%.cpp tests/sim/sim_check.hpp tests/sim/sim_measure.hpp $(SIM_CORE_LIB) $(BUILD)/host/libbezkick.a
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) -I$(ENGINE_DIR) -Itests/sim $< $(SIM_CORE_LIB) $(BUILD)/host/libbezkick.a $(SIM_LIBS) -lm -o $@

check-sim-physics: $(SIM_TEST_BINS)
	@tools/run-tests.sh -j $(CHECK_JOBS) $(SIM_TEST_BINS)
CHECK_TARGETS += check-sim-physics

.PHONY: nao_sim check-sim-mjcf check-sim-physics

# ---------------------------------------------------------------------------- lockstep
# A stand-in firmware (tests/sim/stand_responder.cpp) so the transport loop is tested on its own.
$(SIM_BUILD)/stand_responder: tests/sim/stand_responder.cpp $(SIM_CORE_LIB) $(BUS_LIB) | $(BUS_GEN)
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) $(BUS_CFLAGS) $< $(SIM_CORE_LIB) $(BUS_LIB) $(SIM_LIBS) $(BUS_LIBS) -o $@

# Same seed, same outcome file (wall-clock keys aside), over LCM and DDS, in a private netns.
check-sim-lockstep: $(BIN)/nao_sim $(SIM_BUILD)/stand_responder
	tools/netns-run.sh tests/sim/lockstep_repeat.sh $(BIN)/nao_sim "$(SIM_BUILD)/stand_responder --idle 30" $(SIM_BUILD)/lockstep
CHECK_TARGETS += check-sim-lockstep
.PHONY: check-sim-lockstep

# Refusals (ball on a foot or behind the robot, bad rig values) and a real-time run without
# firmware failing, from the command line.
check-sim-cli: $(BIN)/nao_sim
	tools/netns-run.sh tests/sim/cli_checks.sh $(BIN)/nao_sim $(SIM_BUILD)/cli
CHECK_TARGETS += check-sim-cli
.PHONY: check-sim-cli

# A recorded run replayed to PNG frames (nao_replay, headless EGL).
check-sim-replay: $(BIN)/nao_sim $(BIN)/nao_replay $(SIM_BUILD)/stand_responder
	tools/netns-run.sh tests/sim/replay_check.sh $(BIN)/nao_sim $(BIN)/nao_replay $(SIM_BUILD)/stand_responder $(SIM_BUILD)/replay
CHECK_TARGETS += check-sim-replay
.PHONY: check-sim-replay

# ---------------------------------------------------------------------------- with bezkickd
# Standing under bezkickd's stand behaviour (10 s, tilt < 2 deg) and lockstep determinism with
# the real firmware; the speed bench. Need bezkickd (mk/runtime.mk builds it).
BEZKICKD := $(BIN)/bezkickd
check-sim-stand: $(BIN)/nao_sim $(BEZKICKD)
	tools/netns-run.sh tests/sim/stand_bezkickd.sh $(BIN)/nao_sim $(BEZKICKD) $(SIM_BUILD)/stand
CHECK_TARGETS += check-sim-stand
SIM_BENCH_FW := $(BEZKICKD)
SIM_BENCH_FW_CMD := $(BEZKICKD) --motions motions
bench-sim: $(BIN)/nao_sim $(SIM_BENCH_FW)
	@tools/netns-run.sh tests/sim/bench_sim.sh $(BIN)/nao_sim "$(SIM_BENCH_FW_CMD)" $(SIM_BUILD)/bench
BENCH_TARGETS += bench-sim
.PHONY: check-sim-stand bench-sim

# The simulator's validation figures as JSON (make experiments' validation table).
$(SIM_BUILD)/sim_validate: tests/sim/sim_validate.cpp tests/sim/sim_measure.hpp $(SIM_CORE_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) -Itests/sim $< $(SIM_CORE_LIB) $(SIM_LIBS) -lm -o $@
sim_validate: $(SIM_BUILD)/sim_validate
ALL_TARGETS += sim_validate
.PHONY: sim_validate

# Diagnostic (not a test): a scenario with bk_engine in-process, no transport.
$(SIM_BUILD)/engine_inproc: tests/sim/engine_inproc.cpp $(SIM_CORE_LIB) $(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) -I$(ENGINE_DIR) -I$(LOADER_DIR) $< $(SIM_CORE_LIB) $(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a $(SIM_LIBS) -lcjson -lm -o $@

# mk/motion.mk - the motion part: bezkick-motion tool and the motion-file checks.
#   build/bin/bezkick-motion   check / describe / sample motion files (firmware/cli)
#   make check-motion          schema-validate motions/*.json (Debian python3-jsonschema), run
#                              `bezkick-motion check motions/*.json`, and prove the sampled
#                              motions (authored, planned for a ball in the -0.3 rad region
#                              or, for the side kicks, in the middle of their band,
#                              mirrored, mirrored and planned with a ball at the region's
#                              outer side, the reach clamped; and, the ball at the region's
#                              centre, at both edges of the direction band the planner serves
#                              the motion for) continuous in position and velocity, no limb
#                              faster than 2.5 m/s or rad/s (tests/motion/check_continuity.py).

MOTION_TOOL := $(BIN)/bezkick-motion
MOTION_FILES := $(filter-out %.schema.json,$(wildcard motions/*.json))

$(MOTION_TOOL): firmware/cli/bezkick_motion.c firmware/cli/bk_cli_joints.c firmware/cli/bk_cli_joints.h \
		firmware/cli/bk_cli_feet.c firmware/cli/bk_cli_feet.h \
		$(wildcard $(LOADER_DIR)/*.h) $(ENGINE_HDR) \
		$(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a | $(BIN) $(DEPS_STAMP)
	$(CC) $(LOADER_WARN) $(CFLAGS_host) -I$(ENGINE_DIR) -I$(LOADER_DIR) $(filter %.c,$^) \
		$(BUILD)/host/libbezkick_loader.a $(BUILD)/host/libbezkick.a -lcjson -lm -o $@

# Samples go to a private directory per run (several engineers may run `make check` at once).
check-motion: $(MOTION_TOOL) | $(DEPS_STAMP)
	@$(PYTHON) tests/motion/validate_schema.py motions/motion.schema.json $(MOTION_FILES)
	$(MOTION_TOOL) check motions/*.json
	@mkdir -p $(BUILD)
	@set -e; d=$$(mktemp -d $(BUILD)/motion-check.XXXXXX); \
	for f in $(MOTION_FILES); do \
	  b=$$d/$$(basename $$f .json); \
	  : "the other foot than the one the motion was authored for: the mirrored motion"; \
	  other=left; grep -q '"kicking_foot": *"left"' $$f && other=right; \
	  $(MOTION_TOOL) sample $$f > $$b.csv; \
	  $(MOTION_TOOL) sample $$f --dt 0.001 --velocity > $$b.fine.csv; \
	  $(MOTION_TOOL) sample $$f --dt 0.001 --velocity --foot $$other > $$b.mirror.csv; \
	  pb=0.16,-0.105,-0.1925; pm=0.165,0.125,-0.1925; pd=-17.188733853924695; \
	  case $$(basename $$f .json) in kick_inside) pd=45 ;; kick_cross) pd=80 ;; kick_side) pd=-85 ;; kick_diag) pd=-45 ;; kick_wide) pd=-72 ;; esac; \
	  if [ "$$pd" != -17.188733853924695 ]; then \
	    : "side kicks cannot kick every way: plan them in the middle of the range the planner chooses them for (inside kicks inward, kick_side, kick_diag and kick_wide outward), 5 mm off the kick position"; \
	    set -- $$($(MOTION_TOOL) region $$f --direction $$pd); \
	    pb=$$(awk -v x=$$2 -v y=$$3 'BEGIN { printf "%.4f,%.4f,-0.1925", x + 0.005, y + 0.005 }'); \
	    pm=$$(awk -v x=$$2 -v y=$$3 'BEGIN { printf "%.4f,%.4f,-0.1925", x + 0.005, -y - 0.005 }'); \
	  fi; \
	  $(MOTION_TOOL) sample $$f --dt 0.001 --velocity --ball $$pb --direction $$pd > $$b.planned.csv; \
	  $(MOTION_TOOL) sample $$f --dt 0.001 --velocity --foot $$other --ball $$pm --direction $$(awk -v d=$$pd 'BEGIN { print -d }') > $$b.planned-mirror.csv; \
	  : "and at the edges of the band the planner serves it for (bk_kick_choose_motion_foot; the yaw the feet turn by, and so their rate, grows towards one end), the ball at the region's centre, both feet"; \
	  edges=""; case $$(basename $$f .json) in \
	    kick_long) edges="-29.9 16.4" ;; \
	    kick_forward) edges="-30.1 -42.4" ;; \
	    kick_inside) edges="16.6 49.9" ;; \
	    kick_cross) edges="90" ;; \
	    kick_side) edges="-74.6 -90" ;; \
	    kick_diag) edges="-30.1 -42.6 -63.9" ;; \
	    kick_wide) edges="-64.1 -74.4" ;; \
	  esac; \
	  for e in $$edges; do \
	    set -- $$($(MOTION_TOOL) region $$f --direction $$e); \
	    $(MOTION_TOOL) sample $$f --dt 0.001 --velocity --ball $$2,$$3,-0.1925 --direction $$e > $$b.edge$$e.csv; \
	    $(MOTION_TOOL) sample $$f --dt 0.001 --velocity --foot $$other --ball $$2,$$(awk -v y=$$3 'BEGIN { print -y }'),-0.1925 --direction $$(awk -v d=$$e 'BEGIN { print -d }') > $$b.edge$$e-mirror.csv; \
	  done; \
	  edgecsv=$$(ls $$b.edge*.csv 2>/dev/null || true); \
	  $(PYTHON) tests/motion/check_continuity.py $$f $$b.csv $$b.fine.csv $$b.mirror.csv $$b.planned.csv $$b.planned-mirror.csv $$edgecsv; \
	done; rm -rf $$d
	@# Feasibility: the IK reaches every frame of every motion, authored and mirrored, on each
	@# robot model (issue 3's "no unreachable frame"); an unknown model is a usage error.
	@set -e; for f in $(MOTION_FILES); do for r in nao_v5 nao_v4 nao_v33; do for m in "--foot right" "--foot left"; do \
	  note=$$($(MOTION_TOOL) sample $$f --joints --robot $$r $$m 2>&1 >/dev/null | grep -- '--joints:'); \
	  case "$$note" in *"frames reachable"*) ;; *) echo "check-motion: $$f $$r $$m: $$note" >&2; exit 1 ;; esac; \
	done; done; done; echo "check-motion: every motion reachable on nao_v5, nao_v4, nao_v33 (authored and mirrored)"
	@if $(MOTION_TOOL) sample motions/kick_forward.json --joints --robot nao_v9 >/dev/null 2>&1; then \
	  echo "check-motion: an unknown --robot was accepted" >&2; exit 1; fi

ALL_TARGETS += $(MOTION_TOOL)
CHECK_TARGETS += check-motion
.PHONY: check-motion

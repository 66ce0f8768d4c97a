# mk/logs.mk - bezkick's LCM traffic as MCAP, on a Foxglove WebSocket and as trace CSV
# (tools/bk_logs.py, issue 23; docs/logs.md). Named to sort after mk/runtime.mk (LCM_PY_STAMP,
# RT_TEST_DIR).
#
#   make logs-venv   build/venv/logs: Debian's python3 + the PyPI packages below (lcm for the
#                    bus, mcap to write/read MCAP, foxglove-sdk for the live server)
#   make check-logs  a SIL kick recorded live and by lcm-logger, read back with the mcap
#                    library, served to a Foxglove WebSocket client, converted to the trace CSV
#                    (equal to nao_sim's own) and replayed; SKIPPED only when PyPI is unreachable
LOGS_VENV := $(BUILD)/venv/logs
LOGS_PKGS := lcm==1.5.3 mcap==1.6.0 foxglove-sdk==0.30.3
logs-venv: | $(DEPS_STAMP)
	@$(RT_TEST_DIR)/peer_venv.sh $(LOGS_VENV) $(LOGS_PKGS)
check-logs: logs-venv $(LCM_PY_STAMP) $(BIN)/bezkickd $(BIN)/nao_sim $(BIN)/nao_replay
	@if [ -f $(LOGS_VENV)/SKIP ]; then echo "check-logs: SKIPPED: $$(cat $(LOGS_VENV)/SKIP)"; else \
	  tools/netns-run.sh tests/logs/logs_check.sh $(BUILD) $(LOGS_VENV)/bin/python $(BUILD)/logs-check; fi
CHECK_TARGETS += check-logs
CHECK_BUILD += logs-venv
.PHONY: logs-venv check-logs

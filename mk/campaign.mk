# SIL campaigns (issue 26): tools/campaign.py runs any set of trials on this machine or on a
# Ray cluster; Ray comes from PyPI into a venv of its own (Debian 12 has no Ray package).
CAMPAIGN_VENV := $(BUILD)/venv-campaign
CAMPAIGN_PY := $(CAMPAIGN_VENV)/bin/python3
RAY_VERSION := 2.60.0
OPTUNA_VERSION := 5.0.0
CAMPAIGN_STAMP := $(CAMPAIGN_VENV)/.ok-ray-$(RAY_VERSION)-optuna-$(OPTUNA_VERSION)

# --system-site-packages: Debian's numpy/matplotlib stay visible (make experiments RUNNER=ray).
$(CAMPAIGN_STAMP): | $(DEPS_STAMP)
	rm -rf $(CAMPAIGN_VENV)
	$(PYTHON) -m venv --system-site-packages $(CAMPAIGN_VENV)
	$(CAMPAIGN_PY) -m pip install -q --disable-pip-version-check ray==$(RAY_VERSION) \
	    optuna==$(OPTUNA_VERSION)
	touch $@
campaign-venv: $(CAMPAIGN_STAMP)

# local vs a local Ray cluster, retries, bad SPEC lines, Ctrl-C (tests/campaign).
check-campaign: $(BIN)/bezkickd $(BIN)/nao_sim $(CAMPAIGN_STAMP)
	RAY_USAGE_STATS_ENABLED=0 $(CAMPAIGN_PY) tests/campaign/test_campaign.py

# Tune one kick in SIL (tools/tune_kick.py --help); a long run, not part of make check.
tune-kick: $(BIN)/bezkickd $(BIN)/nao_sim $(BIN)/bezkick-motion $(CAMPAIGN_STAMP)
	RAY_USAGE_STATS_ENABLED=0 $(CAMPAIGN_PY) tools/tune_kick.py $(TUNE_ARGS)

CHECK_TARGETS += check-campaign
# PyPI downloads overlap the compilers in make check's parallel build.
CHECK_BUILD += $(CAMPAIGN_STAMP)
.PHONY: campaign-venv check-campaign tune-kick

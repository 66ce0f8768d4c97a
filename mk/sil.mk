# SIL experiments (issue 7): make demo, make experiments, and the SIL checks in make check.
# Owned by the experiments part. Python is Debian's interpreter ($(PYTHON)).
SIL_TOOLS := tools/sil_run.py tools/sil_stats.py tools/plot_results.py tools/experiments.py \
	tools/demo.py
SIL_BINS := $(BIN)/bezkickd $(BIN)/nao_sim

# Pure parts (statistics, deviation, report writing, the runner against fake processes).
check-sil-unit: | $(DEPS_STAMP)
	$(PYTHON) -m unittest discover -s tests/sil/unit -p 'test_*.py'

# The short SIL test: one kick and one pendulum trial against the real firmware and sim.
check-sil: $(SIL_BINS) | $(DEPS_STAMP)
	$(PYTHON) tests/sil/sil_short.py

# The README's first command: build everything, kick once, print one line, draw the kick.
demo: all
	$(PYTHON) tools/demo.py $(if $(VIA),--via $(VIA))

# The paper's section 5: writes docs/results.md, docs/results.json and the plots in docs/.
# ONLY=name runs one experiment (straight, side, mirrored, pendulum, balance).
# RUNNER=ray runs every trial as a task on a Ray cluster (ADDRESS=..., else a local one started
# for the run; tools/campaign.py): the results are byte for byte the local runner's.
experiments: all $(if $(filter ray,$(RUNNER)),$(CAMPAIGN_STAMP))
	$(if $(filter ray,$(RUNNER)),$(CAMPAIGN_PY),$(PYTHON)) tools/experiments.py \
	    $(if $(ONLY),--only $(ONLY)) $(if $(JOBS),--jobs $(JOBS)) \
	    $(if $(RUNNER),--runner $(RUNNER)) $(if $(ADDRESS),--address $(ADDRESS))
	$(PYTHON) tools/readme_results.py

# README.md's results tables are docs/results.md's (tools/readme_results.py): stale tables fail.
check-readme-results:
	$(PYTHON) tools/readme_results.py --check

CHECK_TARGETS += check-sil-unit
CHECK_TARGETS += check-readme-results
CHECK_TARGETS += check-sil
.PHONY: check-sil-unit check-sil demo experiments check-readme-results

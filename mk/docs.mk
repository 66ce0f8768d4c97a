# mk/docs.mk - the examples of README.md and docs/*.md run as printed (issue 23): every fenced
# block marked <!-- example ... --> (tests/docs/run_examples.py says how), in a private network
# namespace, so the check breaks when the docs drift from the programs.
check-docs-examples: all peer-venv
	tools/netns-run.sh $(PYTHON) tests/docs/run_examples.py
CHECK_TARGETS += check-docs-examples
.PHONY: check-docs-examples

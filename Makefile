# DirectGeo — make setup | demo | test | zip | bench | fuzz
SHELL := /bin/bash
.ONESHELL:
.SHELLFLAGS := -euo pipefail -c
PY := .venv/bin/python
ENV := source tools/env.sh
DEMO_OUT ?= demo_output

.PHONY: setup demo test test-fast zip bench fuzz clean

setup:
	@tools/setup.sh

demo: setup
	@$(ENV); $(PY) tools/demo.py --output "$(DEMO_OUT)"

test: setup
	@$(ENV); $(PY) -m pytest $(PYTEST_ARGS)

zip: setup
	@$(PY) tools/make_zip.py --output dist

bench: setup
	@$(ENV); $(PY) bench/run_all.py

fuzz: setup
	@$(ENV); DIRECTGEO_FUZZ_EXAMPLES=$${DIRECTGEO_FUZZ_EXAMPLES:-20000} $(PY) -m pytest tests/test_fuzz.py -q -s

clean:
	rm -rf .build dist $(DEMO_OUT) .hypothesis

# DirectGeo — make setup | demo | test | test-qgis340 | test-qgis344 | zip | ts | bench | fuzz
SHELL := /bin/bash
.ONESHELL:
.SHELLFLAGS := -euo pipefail -c
PY := .venv/bin/python
ENV := source tools/env.sh
DEMO_OUT ?= demo_output

.PHONY: setup demo test test-fast test-qgis340 test-qgis344 zip ts bench fuzz desktop-trial clean

setup:
	@tools/setup.sh

demo: setup
	@$(ENV); $(PY) tools/demo.py --output "$(DEMO_OUT)"

test: setup
	@.venv/bin/ruff check --no-cache .
	@$(ENV); $(PY) -m pytest $(PYTEST_ARGS)

# The same suite on newer QGIS, in Debian root filesystems built once under
# ~/.cache/directgeo (tools/qgis_root.sh; needs root): 3.40 LTR gates CI,
# 3.44 (sid, which moves) is for developers.
test-qgis340:
	@tools/qgis_root.sh trixie test PYTEST_ARGS="$(PYTEST_ARGS)"

test-qgis344:
	@tools/qgis_root.sh sid test PYTEST_ARGS="$(PYTEST_ARGS)"

# The ZIP carries the translations compiled by lrelease (i18n/*.qm are built, not committed).
zip: setup
	@$(PY) tools/make_zip.py --output dist

# Refresh i18n/*.ts from the sources (pylupdate5; existing translations kept,
# vanished strings dropped; then translate what is unfinished, e.g. in Qt
# Linguist) and compile them into i18n/*.qm for a plugin run from this tree.
ts: setup
	@$(PY) tools/translations.py update
	@$(PY) tools/translations.py release i18n
	@$(PY) tools/translations.py status

bench: setup .venv-bench/.done .venv-orthority/.done
	@$(ENV); $(PY) bench/run_all.py

# cameratransform (the comparison of bench/bench_projection.py) needs newer
# numpy/scipy wheels than Debian's QGIS stack: it gets a venv of its own.
.venv-bench/.done: bench/requirements-bench.txt
	@/usr/bin/python3 -m venv .venv-bench
	@.venv-bench/bin/pip install --quiet --disable-pip-version-check -r bench/requirements-bench.txt
	@touch $@

# orthority (the comparison of bench/bench_vs_orthority.py) needs opencv-python,
# which clashes with .venv-bench's headless OpenCV, and Python >= 3.10: its own
# venv.  Never a dependency of the plugin.
.venv-orthority/.done: bench/requirements-orthority.txt
	@/usr/bin/python3 -m venv .venv-orthority
	@.venv-orthority/bin/pip install --quiet --disable-pip-version-check -r bench/requirements-orthority.txt
	@touch $@

fuzz: setup
	@$(ENV); DIRECTGEO_FUZZ_EXAMPLES=$${DIRECTGEO_FUZZ_EXAMPLES:-20000} $(PY) -m pytest tests/test_fuzz.py tests/test_calibration_file_fuzz.py -q -s
	@$(ENV); DIRECTGEO_HOSTILE_QGIS_PROCESS=1 $(PY) -m pytest tests/test_hostile_runs.py -q -k qgis_process

# The real QGIS desktop under Xvfb at 1280 × 800 and 1600 × 1000, the plugin
# installed from the ZIP: screenshots and issue 15's checklist in
# .build/desktop-trial (TRIAL_ARGS=--update-docs also writes docs/photo_dock*.png).
desktop-trial: zip
	@/usr/bin/python3 tools/desktop_trial.py $(TRIAL_ARGS)

clean:
	rm -rf .build dist $(DEMO_OUT) .hypothesis

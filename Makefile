# gaitstudy: `make run` runs the default job, `make test` the test suite (pytest, then `make regress`);
# both create .venv if missing.  `make regress` runs every study of studies/regression/ into a fresh
# results/regression/<study>/ and checks it against baselines/<study>.json (README "Regression runs").
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
REGRESSION_STUDIES := $(sort $(wildcard studies/regression/*.yaml))
REGRESSION_OUT ?= results/regression
REGRESSION_JOBS ?= 2
# pytest-xdist workers for `make unit` (0: in this process), a test module per worker (its module fixtures
# are built once: 4 min 30 s against 4 min 57 s spread test by test); --durations prints where the time goes
TEST_WORKERS ?= 2

.PHONY: run test unit regress bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,cluster]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/gaitstudy run studies/able_bodied.yaml
	$(BIN)/gaitstudy report results/able_bodied

test: unit regress

unit: $(STAMP)
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadscope --durations=15

regress: $(STAMP)
	rm -rf $(REGRESSION_OUT) && mkdir -p $(REGRESSION_OUT)
	@start=$$(date +%s); failed=""; \
	for study in $(REGRESSION_STUDIES); do \
	  name=$$(basename $$study .yaml); \
	  $(BIN)/gaitstudy run $$study --out $(REGRESSION_OUT) --jobs $(REGRESSION_JOBS) > $(REGRESSION_OUT)/$$name.log 2>&1; \
	  $(BIN)/gaitstudy check $(REGRESSION_OUT)/$$name --baseline baselines/$$name.json || failed="$$failed $$name"; \
	done; \
	total=$(words $(REGRESSION_STUDIES)); bad=$$(echo $$failed | wc -w); \
	echo "regression suite: $$total studies in $$(( $$(date +%s) - start )) s"; \
	if [ -n "$$failed" ]; then echo "regression check failed:$$failed"; fi; \
	echo "regression: $$(( total - bad )) passed, $$bad failed"; \
	test -z "$$failed"

bench: $(STAMP)
	$(BIN)/gaitstudy bench

clean:
	rm -rf $(VENV) .pytest_cache

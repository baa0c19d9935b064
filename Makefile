# contactst make targets.  `make test` runs the fast suite, `make slow` the
# verification marches (tens of minutes), `make bench` the march benchmark.
PYTHON ?= python

.PHONY: install test slow bench

install:
	$(PYTHON) -m pip install -e '.[test]'

test:
	$(PYTHON) -m pytest

slow:
	$(PYTHON) -m pytest -m slow -v

bench:
	OMP_NUM_THREADS=1 $(PYTHON) benchmarks/march.py --out benchmarks/march-result.json

# The two commands of the README:
#   make demo   install everything, then run the default study (scenes/maqueda2007.toml)
#   make test   install everything, then run the test suite
VENV ?= $(CURDIR)/.venv
OUT ?= out
PYTEST_ARGS ?=

.PHONY: install demo test tables bench clean

install:
	@sh scripts/install.sh $(VENV)

demo: install
	$(VENV)/bin/rotblade run scenes/maqueda2007.toml --out $(OUT)

test: install
	$(VENV)/bin/python -m pytest $(PYTEST_ARGS)

tables: install
	$(VENV)/bin/rotblade tables --out $(OUT)

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache

# Convenience wrapper around ./do.sh (which needs only /bin/sh: a fresh Debian has no make).
.PHONY: install demo test tables clean
install demo test tables:
	./do.sh $@
clean:
	rm -rf .venv out .pytest_cache

# `make run`: set up, then the main job. `make test`: set up, then every test (fails loudly).
SHELL := /bin/bash
ENV := source $(CURDIR)/setup.bash &&

.PHONY: setup run test unit rostest bench images

setup:
	@tools/setup.sh

run: setup
	@$(ENV) tools/demo.sh

test: setup unit rostest

unit:
	@$(ENV) python3 -m pytest -q test/unit

rostest:
	@$(ENV) tools/run_rostests.sh

bench: setup
	@$(ENV) for b in bench/*.py; do echo "== $$b"; python3 $$b || exit 1; done

images: setup
	@$(ENV) python3 tools/make_library_images.py

# safedoor: `make demo` and `make test` set up what is missing, build, and run.
# Set-up installs Debian packages with apt-get (only those missing), creates .venv with the Python packages
# of python/requirements.txt at the exact versions of python/constraints.txt (`make lock` refreshes them) and the safedoor
# package (editable, with its compiled extension). A second run does nothing again, and the build prints
# one line when nothing needed building (scripts/quiet_build.sh; the whole output: build/build.log).

APT_PACKAGES := cmake g++ make pkg-config libeigen3-dev liborocos-kdl-dev liburdfdom-dev liburdfdom-tools \
                libmujoco-dev libqhull-dev pybind11-dev libtinyxml2-dev libgtest-dev libxml2-utils \
                libosmesa6-dev ffmpeg
PYTHON ?= python3
VENV := .venv
VPY := $(CURDIR)/$(VENV)/bin/python
BUILD := build
JOBS ?= 2
STAMP_APT := $(VENV)/.apt-ok
STAMP_PY := $(VENV)/.python-ok

.PHONY: all setup build lock results-table test test-cpp test-python test-sanitize demo study study-docs suite bench clean

all: build

setup: $(STAMP_APT) $(STAMP_PY)

$(STAMP_APT):
	@missing=$$(for p in $(APT_PACKAGES); do dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "setup: installing Debian packages:" $$missing; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; \
	fi
	@mkdir -p $(VENV) && touch $@

$(STAMP_PY): python/pyproject.toml python/requirements.txt python/constraints.txt Makefile | $(STAMP_APT)
	@test -x $(VPY) || $(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q -c python/constraints.txt pip setuptools wheel
	$(VPY) -m pip install -q -c python/constraints.txt -r python/requirements.txt
	$(VPY) -m pip install -q --no-deps --no-build-isolation -e python
	@touch $@

# Refreshes python/constraints.txt: the newest versions python/requirements.txt allows, in a fresh venv (needs the package
# index), its comment lines kept. Then `make build test` and commit both files.
LOCK_VENV := $(BUILD)/lock-venv
lock:
	rm -rf $(LOCK_VENV) && $(PYTHON) -m venv $(LOCK_VENV)
	$(LOCK_VENV)/bin/pip install -q --upgrade pip
	$(LOCK_VENV)/bin/pip install -q --upgrade -r python/requirements.txt
	{ grep '^#' python/constraints.txt; $(LOCK_VENV)/bin/pip freeze --all; } > python/constraints.txt.new
	mv python/constraints.txt.new python/constraints.txt
	rm -rf $(LOCK_VENV)
	@echo "lock: python/constraints.txt rewritten; run make build test, then commit it" 

$(BUILD)/CMakeCache.txt: | setup
	cmake --log-level=WARNING -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE=$(VPY)

build: setup $(BUILD)/CMakeCache.txt
	@sh scripts/quiet_build.sh $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure

test-cpp: build
	cd $(BUILD) && ctest --output-on-failure -E pytest

test-python: build
	$(VPY) -m pytest -q test/python

# The C++ tests under AddressSanitizer and UndefinedBehaviorSanitizer (the Python module is left out:
# the interpreter is not built with ASan).
test-sanitize: setup
	cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSAFEDOOR_SANITIZE=ON -DSAFEDOOR_PYTHON=OFF
	cmake --build $(BUILD)-asan -j$(JOBS)
	cd $(BUILD)-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure

# The paper's experiment (section 4) as it was performed, with the default options: the 0.4 m door, ajar at
# 30 deg, is closed first, then opened with a 3 kg box in its way (one close-open cycle); then a video of an
# opening and a still at event b (the door meets the box), rendered after the run.
demo: build
	@echo "demo: 1/3 the paper's experiment as it was performed (K 4000 N/m, B 80 Ns/m, (18) every 10 ms): close, then open"
	$(VPY) scripts/door_cycles.py --cycles 1 --paper --out out/demo/paper
	@echo "demo: 2/3 the same experiment with the defaults (docs/impedance_recommendation.json)"
	$(VPY) scripts/door_cycles.py --cycles 1 --out out/demo/defaults
	$(VPY) scripts/side_by_side.py out/demo/paper/01-open out/demo/defaults/01-open --out out/demo/paper_vs_defaults.png \
	  --title "the opening (Fig. 3): as the paper performed it (left), with the defaults (right)"
	@echo "demo: 3/3 a video of an opening with the defaults"
	$(VPY) scripts/open_door.py --out out/demo/video --video out/demo/door.mp4 --still out/demo/door.png
	@echo "demo: see out/demo/paper_vs_defaults.png (the opening, Fig. 3, side by side), out/demo/paper/ and" \
	      "out/demo/defaults/ (each: campaign.png, summary.json, 01-close/, 01-open/), out/demo/door.mp4 and out/demo/door.png"

# Choosing K and B (docs/study.md): per law (the paper's and the bounded stop law) an adaptive search of a 3 x 3
# grid (pruned: a point stops at its first failure) over the doors of models/doors/study.toml: its eight named
# doors and 24 drawn from its two families (free doors, and doors with the hinge's mechanics), then each law's
# recommendation on 48 held-out doors drawn with another seed; a second run reuses the finished runs. Writes
# out/study only; `make study-docs` then copies its heatmap and recommendation to docs/.
STUDY_LAWS ?= paper,bounded
STUDY_ARGS ?= --scenarios models/doors/study.toml --stiffness 1000,2000,4000 --damping 80,200,400 \
              --law $(STUDY_LAWS) --sample 24 --seed 1 --validate 48 --validate-seed 2 --adaptive --prune --margin 0.04
study: build
	$(VPY) scripts/select_impedance.py $(STUDY_ARGS) --out out/study
	@echo "study: see out/study/report.md, out/study/recommendation.json and out/study/heatmaps.png" \
	      "(make study-docs copies them to docs/)"

# The README's figure and the door scripts' default K/B (docs/impedance_recommendation.json) from out/study.
study-docs:
	@test -f out/study/recommendation.json || { echo "study-docs: no out/study/recommendation.json: run make study first"; exit 1; }
	cp out/study/heatmaps.png docs/impedance_heatmaps.png
	cp out/study/recommendation.json docs/impedance_recommendation.json
	cp out/study/report.md docs/impedance_study_report.md
	@echo "study-docs: docs/impedance_heatmaps.png, docs/impedance_recommendation.json, docs/impedance_study_report.md"

# The README's results table (the paper's figures beside this project's, with the paper's K/B and the
# recommended ones from docs/impedance_recommendation.json): two runs of the paper's experiment, about a minute.
results-table: build
	$(VPY) scripts/results_table.py --readme README.md

# The door suite (docs/door-suite.md): every door of models/doors/suite.toml opened (and closed where it says so)
# with the defaults and with the paper's K and B, each a report card; a door that fails its contract is a
# finding, not a failure of make (exit status 1 is let through, bad input is not).
suite: build
	$(VPY) scripts/door_suite.py --suite models/doors/suite.toml --out out/suite || [ $$? -eq 1 ]
	$(VPY) scripts/door_suite.py --suite models/doors/suite.toml --out out/suite-paper --paper || [ $$? -eq 1 ]
	@echo "suite: see out/suite/report.md (the defaults) and out/suite-paper/report.md (the paper's K and B)"

# Every benchmark (about 3 minutes); rewrites docs/benchmarks.md and docs/bench_scaling.png.
bench: build
	sh bench/run_all.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(BUILD)-asan

# dron_path: the two commands of the README, and what they need.
#   make mission   set up, build, fly the whole mission headless on the square map (results/<timestamp>/)
#   make test      set up, build, run every test: lint, the unit and system tiers of pytest, every rostest
#   make check     set up, build, run the unit tier alone (no master), in a shuffled order
#   make bench     set up, build, run the thesis's coverage experiment (and the flown cycle flown ideally),
#                  the planners against it, the sonar and simulator benchmarks, and the whole mission's
#                  speed (mission_bench)
#   make table     the thesis's Tables 5.1-5.3 of every mission under results/ (mission_table)
# Set-up is stamped under .make/, so a second run with nothing changed does no set-up work.

SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
.DEFAULT_GOAL := help

ROOT      := $(CURDIR)
STAMPS    := $(ROOT)/.make
VENV      := $(ROOT)/.venv
DEVEL     := $(ROOT)/build/devel
CMAKE_DIR := $(ROOT)/build/cmake
RESULTS   := $(ROOT)/results
TEST_OUT  := $(ROOT)/build/test-results
SYSTEM_PY := /usr/bin/python3

# ROS's own scripts (rostest's hztest, ...) start with `#!/usr/bin/env python3`: the venv, which
# sees Debian's ROS modules, must come before pyenv's python3 on PATH.
export PATH := $(VENV)/bin:$(PATH)
export ROS_TEST_RESULTS_DIR := $(TEST_OUT)/rostest
# Nodes advertise and bind to this address: loopback unless a user opens the graph
# (make mission ROS_IP=<this machine's LAN address>, docs/missions.md, "The ROS graph").
ROS_IP ?= 127.0.0.1
export ROS_IP
ROS := source $(DEVEL)/setup.bash &&

BUILD_INPUTS := Makefile CMakeLists.txt package.xml setup.py $(wildcard msg/*.msg srv/*.srv action/*.action src/*.cpp)

# Bench arguments, e.g. make bench BENCH_ARGS="--maps square --methods Powell"
BENCH_ARGS ?=
# Runs of each fault case in make bench: 18 cases of ~45 s each (docs/missions.md's table: FAULT_REPEAT=5)
FAULT_REPEAT ?= 1
# The methods of the coverage experiment's two runs: the thesis's three, and the set-cover planner flown beside them
BENCH_METHODS ?= Powell COBYLA Nelder-Mead setcover
# Mission arguments, e.g. make mission MISSION_ARGS="map:=L method:=setcover"
MISSION_ARGS ?=
# Table arguments: the folders to tabulate (default: every mission under results/), e.g.
# make table TABLE_ARGS="results/20261215-043950 results/20261215-051200"
TABLE_ARGS ?= $(RESULTS)

.PHONY: help setup build test check unit-test rostest lint bench mission campaign pid-tables table clean

help:
	@echo "make mission  set up, build and fly the whole mission headless (results/<timestamp>/)"
	@echo "make test     set up, build and run every test (lint, pytest's unit and system tiers, rostest)"
	@echo "make check    the unit tier alone (no master, a few minutes), in a shuffled order"
	@echo "make bench    the thesis's coverage experiment (Tables 5.1-5.3; and flown ideally), greedy and set-cover planners, sonar and simulator benchmarks"
	@echo "make pid-tables the thesis's Tables 4.1-4.12 regenerated beside its figures (results/pid_tables/)"
	@echo "make campaign an experiment campaign: CAMPAIGN=campaigns/<file>.yaml (docs/campaigns.md; default the smoke one)"
	@echo "make table    the thesis's Tables 5.1-5.3 of the missions under results/ (results/table/)"
	@echo "make clean    remove the virtualenv, the catkin workspace and stamps"

setup: $(STAMPS)/debian $(STAMPS)/venv

$(STAMPS)/debian: tools/debian-packages.txt tools/install-debian-packages
	bash tools/install-debian-packages
	@mkdir -p $(STAMPS) && touch $@

$(STAMPS)/venv: requirements.txt tools/install-python-deps $(STAMPS)/debian
	DRON_PATH_VENV=$(VENV) SYSTEM_PYTHON=$(SYSTEM_PY) bash tools/install-python-deps
	@touch $@

build: $(STAMPS)/build

# The package is built on its own with CMake (no workspace around it): the devel space lands in
# build/, which rosrun and roslaunch skip when they search the package for executables.  The nodes'
# wrappers start the venv's python, which sees both Debian's ROS modules and pybullet.
$(STAMPS)/build: $(STAMPS)/venv $(BUILD_INPUTS)
	rm -f $(CMAKE_DIR)/CMakeCache.txt && mkdir -p $(CMAKE_DIR)
	{ cmake -S $(ROOT) -B $(CMAKE_DIR) -DCATKIN_DEVEL_PREFIX=$(DEVEL) -DPYTHON_EXECUTABLE=$(VENV)/bin/python \
	    -DCATKIN_ENABLE_TESTING=ON -DCMAKE_BUILD_TYPE=Release && cmake --build $(CMAKE_DIR) -j2; } \
	  > $(CMAKE_DIR)/build.log 2>&1 || { tail -n 40 $(CMAKE_DIR)/build.log; exit 1; }
	@touch $@

# catkin_lint for the package's build files, ruff (ruff.toml) for every Python file: the nodes and
# scripts have no .py suffix, so they are named.
lint: $(STAMPS)/build
	$(ROS) catkin_lint -W2 --strict --ignore package_path_name $(ROOT)
	ruff check src test tools nodes/* scripts/*

# pytest's two tiers (pytest.ini): the unit tier spread over TEST_JOBS processes (pytest-xdist: its
# tests share nothing, and make check proves they pass in any order), then the system tier one test
# at a time (each starts its own master and flies: side by side they would compete for the cores).
TEST_JOBS ?= 2
unit-test: $(STAMPS)/build
	rm -rf $(TEST_OUT) && mkdir -p $(TEST_OUT)
	@status=0; \
	$(ROS) python -m pytest test -q -m "not system" -n $(TEST_JOBS) --junitxml=$(TEST_OUT)/pytest-unit.xml || status=1; \
	$(ROS) python -m pytest test -q -m system --junitxml=$(TEST_OUT)/pytest-system.xml || status=1; \
	exit $$status

# The unit tier alone, its modules and the tests in each shuffled (make check SEED=<n> repeats the
# order printed): every test passes alone and in any order.  On TEST_JOBS cores, as make test's.
SEED ?= $(shell echo $$RANDOM)
check: $(STAMPS)/build
	@echo "make check: the unit tier in random order, seed $(SEED) (make check SEED=$(SEED) repeats it)"
	$(ROS) python -m pytest test -q -m "not system" --random-order-bucket=module --random-order-seed=$(SEED) \
	  -n $(TEST_JOBS) -p no:cacheprovider

# Every .test file runs, whatever the one before it did; the failing ones are named at the end.
rostest: $(STAMPS)/build
	@shopt -s nullglob; failed=(); for t in test/*.test; do \
	  echo "rostest $$t"; \
	  $(ROS) rostest dron_path $$(basename $$t) || failed+=("$$t"); \
	done; \
	if [ $${#failed[@]} -gt 0 ]; then echo "rostest failed: $${failed[*]}"; exit 1; fi

# lint, the unit tests and every rostest all run; then one summary counts every test, and the
# target fails if any part failed.
test: $(STAMPS)/build
	@status=0; \
	$(MAKE) --no-print-directory lint || { echo "lint failed"; status=1; }; \
	$(MAKE) --no-print-directory unit-test || status=1; \
	$(MAKE) --no-print-directory rostest || status=1; \
	python tools/test_summary.py $(TEST_OUT) || status=1; \
	exit $$status

bench: $(STAMPS)/build
	$(ROS) python -m dron_path.bench.sonar
	$(ROS) python -m dron_path.bench.simulator
	$(ROS) python -m dron_path.bench.ekf
	$(ROS) python -m dron_path.bench.coverage --methods $(BENCH_METHODS) --out $(RESULTS)/bench $(BENCH_ARGS)
	$(ROS) python -m dron_path.bench.coverage --methods $(BENCH_METHODS) --occlusion on --flight ideal \
	  --out $(RESULTS)/bench_ideal_flight $(BENCH_ARGS)
	$(ROS) python -m dron_path.bench.planners --out $(RESULTS)/bench
	$(ROS) python -m dron_path.bench.planners --scale --out $(RESULTS)/bench
	$(ROS) python scripts/mission_bench --out $(RESULTS)/bench
	$(ROS) python scripts/mission_bench --missions 1 2 --out $(RESULTS)/bench
	$(ROS) python scripts/fault_bench --repeat $(FAULT_REPEAT) --out $(RESULTS)/bench

# The whole mission, headless and as fast as the machine goes; the bag, CSVs, coverage plot and an
# rviz picture of the end (rendered on Xvfb from the bag) land in results/<timestamp>/.
# The graph is closed: a master of its own on a free port, and every node (rospy and roscpp) bound
# to the loopback interface, so neither another shell's `rosnode kill -a` nor a host on the network
# reaches the flying drone.  ROS 1 has no authentication; docs/missions.md says how to open it for a LAN.
mission: $(STAMPS)/build
	@dir=$(RESULTS)/$$(date +%Y%m%d-%H%M%S) && mkdir -p $$dir && echo "mission results in $$dir" && \
	  port=$$($(ROS) python -m dron_path.ros.launching) && echo "mission master on port $$port (ROS_IP=$(ROS_IP))" && \
	  $(ROS) ROS_MASTER_URI=http://$(ROS_IP):$$port roslaunch -p $$port dron_path mission.launch \
	    results_dir:=$$dir real_time_factor:=0 $(MISSION_ARGS); \
	  if [ -f $$dir/mission.bag ]; then $(ROS) python scripts/render_mission $$dir/mission.bag --out $$dir/mission.png && \
	    echo "mission bag (lz4): $$(du -h $$dir/mission.bag | cut -f1)"; fi; \
	  $(ROS) python scripts/mission_result $$dir

# The thesis's Tables 4.1-4.12 regenerated (its grids, moves and 10 repetitions), side by side with its
# figures, in results/pid_tables/table_4_<n>.csv (dron_path.bench.pid_tuning; PID_ARGS="--tables 1 4")
pid-tables: $(STAMPS)/build
	$(ROS) python -m dron_path.bench.pid_tuning --tables all --jobs $$(nproc) --out $(RESULTS)/pid_tables $(PID_ARGS)

# An experiment campaign, maps x methods x replicates on an embedded Dask cluster (docs/campaigns.md):
#   make campaign CAMPAIGN=campaigns/thesis_offline.yaml CAMPAIGN_ARGS="--workers 2"
CAMPAIGN ?= campaigns/smoke.yaml
campaign: $(STAMPS)/build
	$(ROS) python scripts/campaign $(CAMPAIGN) $(CAMPAIGN_ARGS)

table: $(STAMPS)/build
	$(ROS) python scripts/mission_table $(TABLE_ARGS) --out $(RESULTS)/table

clean:
	rm -rf $(VENV) $(STAMPS) build

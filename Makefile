# hri_assembly_task: one-command set-up, tests, the main job and benchmarks.
#   make setup        Debian ROS 1 packages, .venv with pinned requirements, catkin workspace in build/
#   make test         set-up, then the core's pytest suite and the rostest integration tests
#   make run          the main job
#   make bench        benchmarks, printing their figures
#   make experiments  the evaluation's experiments (config/experiments.yaml) into results/experiments
#   make experiments SET=random N=100 SEED=1   N randomized scenes (config/random_scenes.yaml) into results/random, resumable
#   make report       the README's results sections from results/ (make bench and make experiments end with it)
#   make check-hardware ROBOT=panda|fr3 ROBOT_IP=... [MOVE=1] NATNET=ADDR[:PORT] GRIPPER=PORT   pre-flight check of the cell
#   make franky-sim   an FR3 emulator (franky-sim) on a loopback address: [HOST=127.0.0.1]
SHELL := /bin/bash
.DEFAULT_GOAL := help
ROOT := $(abspath .)
VENV := $(ROOT)/.venv
PY := $(VENV)/bin/python
WS := $(ROOT)/build
STAMPS := $(ROOT)/.stamps
WITH_ENV := source $(ROOT)/env.sh &&
CATKIN_INPUTS := CMakeLists.txt package.xml setup.py $(wildcard msg/*.msg srv/*.srv)

.PHONY: help setup apt test unit rostest run bench experiments report check-hardware franky-sim clean

help:
	@echo "make setup | test | run | bench | experiments [SET=random N=100 SEED=1] | report | check-hardware | franky-sim   (see README.md)"

setup: apt $(STAMPS)/requirements $(WS)/.built

apt:
	@tools/setup_apt.sh

$(PY):
	/usr/bin/python3 -m venv --system-site-packages $(VENV)

$(STAMPS)/requirements: requirements.txt | $(PY)
	$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt
	@mkdir -p $(STAMPS) && touch $@

$(WS)/.built: $(CATKIN_INPUTS) $(STAMPS)/requirements
	@tools/link_workspace.sh
	cd $(WS) && catkin_make --source .src --build .build -DPYTHON_EXECUTABLE=$(PY) -DCATKIN_ENABLE_TESTING=ON -DCMAKE_BUILD_TYPE=Release > $(WS)/build.log 2>&1 \
	  || { tail -40 $(WS)/build.log; exit 1; }
	@# The workspace's source space is the source tree itself (ROS_PACKAGE_PATH, catkin_find), not
	@# the linked view it was built from, so each launch, test and script is found once.
	@printf '%s' "$(ROOT)" > $(WS)/devel/.catkin
	@touch $@

test: setup
	$(MAKE) --no-print-directory unit
	$(MAKE) --no-print-directory rostest

unit:
	$(WITH_ENV) python -m pytest test/unit --durations=20

rostest:
	$(WITH_ENV) tools/run_rostests.sh

run: setup
	$(WITH_ENV) tools/run.sh $(ARGS)

bench: setup
	$(WITH_ENV) python bench/run_all.py
	$(MAKE) --no-print-directory report

# GROUP=table_5_1|ours|faults|robustness (comma-separated) runs only those groups of config/experiments.yaml;
# PROFILE: franka_sim's fidelity profile (realistic, the default, or ideal); METHOD: the controller's method
# (ours, the default, or thesis). Without either: config evaluation.run.combinations (every experiment
# realistic / ours, Table 5.1's also realistic / thesis and ideal / ours).
# OUT: where the results go (results/experiments, with SET=random results/random; make report reads
# results/experiments, results/robustness and results/random).
# MERGE=1: run the selection (GROUP=, PROFILE=, METHOD=) into an OUT that holds a whole run and keep its other
# runs (their bags evaluated again; provenance.json's reruns names the rerun).
# SET=random: N scenes (default 100) drawn with SEED (default 1) within config/random_scenes.yaml's
# ranges, each reachable, written to OUT/scenes.yaml and run (issue #15 item 3; 2-3 min wall each here);
# the same SEED gives the same scenes, and a rerun skips the scenes OUT/metrics.csv has rows for.
PROFILE ?=
METHOD ?=
SET ?=
N ?= 100
SEED ?= 1
OUT ?= $(if $(filter random,$(SET)),results/random,results/experiments)
EXPERIMENT_SOURCE = $(if $(filter random,$(SET)),--random $(N) --seed $(SEED),--experiments config/experiments.yaml)
experiments: setup
	@case "$(SET)" in ""|random) ;; *) echo "make experiments: SET=$(SET): expected SET=random or none" >&2; exit 2;; esac
	$(WITH_ENV) python scripts/run_experiments $(EXPERIMENT_SOURCE) --out $(OUT) \
	  $(if $(GROUP),--group $(GROUP)) $(if $(PROFILE),--profile $(PROFILE)) $(if $(METHOD),--method $(METHOD)) \
	  $(if $(MERGE),--merge); status=$$?; \
	  $(MAKE) --no-print-directory report; exit $$status

# The README's results sections (between <!-- report:NAME --> markers) from results/ (evaluation/readme.py)
report:
	$(WITH_ENV) python -m hri_assembly_task.evaluation.readme --readme README.md --results results

HOST ?= 127.0.0.1
# The pre-flight check (README "The pre-flight check"): ROBOT=panda|fr3 ROBOT_IP=ADDR [MOVE=1]
# [REALTIME=ignore] NATNET=ADDR[:PORT] [NATNET_LOCAL=ADDR] [NATNET_MULTICAST=1] GRIPPER=PORT; ends with
# one JSON line, exit 1 when a device failed. Nothing moves unless MOVE=1.
check-hardware: setup
	$(WITH_ENV) python scripts/check_hardware $(if $(ROBOT),--robot $(ROBOT)) $(if $(ROBOT_IP),--robot-ip $(ROBOT_IP)) \
	  $(if $(MOVE),--move) $(if $(REALTIME),--realtime $(REALTIME)) \
	  $(if $(NATNET),--natnet $(NATNET)) $(if $(NATNET_LOCAL),--natnet-local $(NATNET_LOCAL)) \
	  $(if $(NATNET_MULTICAST),--natnet-multicast) $(if $(GRIPPER),--gripper $(GRIPPER))

franky-sim: setup
	$(WITH_ENV) python tools/franky_sim_loopback.py --host $(HOST)

clean:
	rm -rf $(WS) $(STAMPS) test_artifacts

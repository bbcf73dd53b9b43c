# semantic_places: the two set-up commands are `make demo` and `make test` (see README.md).
# Everything builds into a catkin workspace inside the checkout (.ws/, git-ignored), with Debian's Python first on
# PATH (a pyenv or venv python3 breaks catkin's configure step; debian_ros_notes.md, section 2).
SHELL := /bin/bash
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export PYTHONNOUSERSITE := 1

WS       := $(CURDIR)/.ws
JOBS     ?= 2
DATA     ?= $(abspath $(CURDIR)/../shared/data)
CATKIN   := catkin_make -C $(WS) -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
            -DPython3_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON
SETUP    := source $(WS)/devel/setup.bash
# A private master and log folders for tests, so they never touch $HOME or another roscore.
TEST_PORT ?= 11611
# Fuzzing and sanitizer builds (fuzz/CMakeLists.txt, Debian's clang, outside catkin): total fuzzing seconds shared by
# the harnesses in `make fuzz` and `make test`; FUZZ_HARNESSES limits the run to some of them.
FUZZ_WS      := $(WS)/fuzz
FUZZ_SECONDS ?= 250
FUZZ_HARNESSES ?=
FUZZ_CMAKE   := cmake -S $(CURDIR)/fuzz -B $(FUZZ_WS) -DCMAKE_BUILD_TYPE=None -DCMAKE_C_COMPILER=clang-14 \
                -DCMAKE_CXX_COMPILER=clang++-14
TEST_ENV := ROS_MASTER_URI=http://127.0.0.1:$(TEST_PORT) ROS_IP=127.0.0.1 ROS_HOME=$(WS)/ros_home \
            ROS_LOG_DIR=$(WS)/ros_home/log SEMANTIC_PLACES_DATA=$(DATA)

.PHONY: all deps link-package build test checks demo bench models test-data clean help fuzz fuzz-build sanitize

all: build

help:
	@echo "make deps   - install the Debian packages (apt; idempotent)"
	@echo "make build  - build into .ws/ (then: source .ws/devel/setup.bash; rosrun semantic_places <tool>)"
	@echo "make test   - deps + build + unit tests, rostests, catkin_lint, format and core checks"
	@echo "make fuzz   - build the libFuzzer harnesses (clang, ASan+UBSan) and run them FUZZ_SECONDS in total"
	@echo "make sanitize - the core unit tests built with ASan+UBSan, run"
	@echo "make demo   - generate a building, train a classifier on it, evaluate it (data the package owns)"
	@echo "make bench  - benchmarks (tables on stdout, JSON in bench_results/)"
	@echo "make models - retrain the shipped default models in models/ from generated buildings"
	@echo "make test-data - regenerate the small simulated bag in test/data/ used by the rostests"
	@echo "make soak   - the whole system on a generated run at 10x for SOAK_MINUTES (10; SOAK_LOOP=1: looped bag)"

deps:
	@bash dev/install_deps.sh

# The workspace's package folder holds a link to each top-level entry of the checkout (not a link to the checkout
# itself, which would contain .ws again and send rosrun's `find -L` round a loop).
link-package:
	@mkdir -p $(WS)/src/semantic_places
	@for f in $$(ls -A $(CURDIR)); do \
	  case "$$f" in .ws|.git) ;; *) ln -sfn $(CURDIR)/$$f $(WS)/src/semantic_places/$$f ;; esac; \
	done
	@find $(WS)/src/semantic_places -maxdepth 1 -xtype l -delete

build: link-package
	$(CATKIN) -j$(JOBS)

checks: build
	@$(SETUP) && bash dev/run_checks.sh $(WS)/build/test_results/static_checks

test: deps build
	rm -rf $(WS)/build/test_results
	mkdir -p $(WS)/ros_home/log
	-bash dev/run_checks.sh $(WS)/build/test_results/static_checks
	-bash dev/check_install.sh $(WS)/build/test_results/static_checks
	@# --force-cmake: catkin caches the devel environment of the configure in build/catkin_generated/setup_cached.sh
	@# as a diff against the environment cmake ran in; configured without the devel setup sourced (a fresh clone),
	@# it exports PYTHONPATH='' to every test and the Python rostests cannot import the package's own messages.
	$(SETUP) && $(TEST_ENV) $(CATKIN) --force-cmake run_tests -j1
	$(MAKE) --no-print-directory fuzz || bash dev/junit_fail.sh fuzz $(WS)/build/test_results/fuzz \
	  "make fuzz failed to build or run (see its log above)"
	$(MAKE) --no-print-directory sanitize || bash dev/junit_fail.sh sanitize $(WS)/build/test_results/sanitize \
	  "make sanitize failed to build or run (see its log above)"
	@catkin_test_results --verbose $(WS)/build/test_results > $(WS)/test_summary.txt; rc=$$?; \
	  cat $(WS)/test_summary.txt; \
	  awk '/^Summary:/ {t=$$2; e=$$4; f=$$6; s=$$8; printf "%d passed, %d failed, %d skipped\n", t-e-f-s, e+f, s}' \
	    $(WS)/test_summary.txt; \
	  exit $$rc

demo: deps build
	$(SETUP) && SEMANTIC_PLACES_DATA=$(DATA) bash dev/demo.sh $(CURDIR)/demo_out

models: deps build
	$(SETUP) && bash dev/train_models.sh

test-data: deps build
	$(SETUP) && bash dev/make_test_data.sh

bench: deps build
	$(SETUP) && SEMANTIC_PLACES_DATA=$(DATA) bash dev/bench.sh $(CURDIR)/bench_results

fuzz-build:
	@$(FUZZ_CMAKE) >/dev/null
	cmake --build $(FUZZ_WS) --target fuzzers -- -j$(JOBS)

fuzz: fuzz-build
	bash fuzz/run_fuzzers.sh $(FUZZ_WS) $(WS)/build/test_results/fuzz $(FUZZ_SECONDS) $(FUZZ_HARNESSES)

sanitize:
	@$(FUZZ_CMAKE) >/dev/null
	cmake --build $(FUZZ_WS) --target sanitize_tests -- -j$(JOBS)
	SEMANTIC_PLACES_DATA=$(DATA) bash fuzz/run_sanitized_tests.sh $(FUZZ_WS) $(WS)/build/test_results/sanitize

clean:
	rm -rf $(WS)

# make replay BAG=your.bag [MODEL=m.yaml] [MAP=labelled_map.yaml] [OUT=dir]: the offline report of any LaserScan bag
# (timeline.png, path.png, semantic_map.png with MAP, report.json/.md; README "Replaying your own bag").
.PHONY: replay
OUT ?= $(CURDIR)/replay_out
replay: build
	@test -n "$(BAG)" || { echo "usage: make replay BAG=path.bag [MODEL=m.yaml] [MAP=map.yaml] [OUT=dir]"; exit 2; }
	$(SETUP) && $(WS)/devel/lib/semantic_places/replay_report --bag $(abspath $(BAG)) --out $(abspath $(OUT)) \
	  $(if $(MODEL),--model $(abspath $(MODEL))) $(if $(MAP),--map $(abspath $(MAP)))

# make soak [SOAK_MINUTES=10] [SOAK_LOOP=1]: the whole system on a generated run played at 10x for SOAK_MINUTES
# (SOAK_LOOP=1: a 60 s bag looped); issue 10, item 4, docs/reliability.md. Memory curve and summary in .ws/soak/.
# `make test` runs short versions (soak.test, soak_loop.test).
.PHONY: soak
SOAK_MINUTES ?= 10
SOAK_LOOP ?=
soak: build
	mkdir -p $(WS)/ros_home/log $(WS)/soak
	$(SETUP) && $(TEST_ENV) rostest semantic_places soak.test duration:=$$(( $(SOAK_MINUTES) * 60 )) \
	  $(if $(SOAK_LOOP),loop:=true) \
	  time_limit:=$$(( $(SOAK_MINUTES) * 120 + 600 )) csv_out:=$(WS)/soak/memory.csv summary_out:=$(WS)/soak/summary.json
	@cat $(WS)/soak/summary.json

# The two commands of the README: `make demo` and `make test`. Both install what is
# missing (setup.sh), configure and build first.
BUILD := build
JOBS ?= $(shell nproc)

.PHONY: setup configure build demo test clean

setup:
	@./setup.sh

configure: setup
	@cmake --preset default > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The embedded default scene (a non-convex shell with an analytic field), 512x512, on
# the CUDA backend where a device is usable and OpenMP otherwise, with its error
# against the independent reference renderer.
demo: build
	$(BUILD)/Testing/Benchmarks/vfray-bench --scene default --size 512x512 --reference --image vfray-demo.ppm

test: build
	cd $(BUILD) && xvfb-run -a ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log

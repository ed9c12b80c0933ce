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

# The embedded default scene (a non-convex shell with an analytic field), 512x512,
# rendered through vtkVFRayMapper (the CUDA backend where a device is usable, OpenMP
# otherwise) and through VTK's projected tetrahedra and Bunyk ray caster, each with its
# error against the independent reference renderer. Writes vfray-demo.png and the scene
# as vfray-demo.vtu.
demo: build
	xvfb-run -a $(BUILD)/Testing/Benchmarks/vfray-demo --size 512 --out vfray-demo

test: build
	cd $(BUILD) && xvfb-run -a ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log

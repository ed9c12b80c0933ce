# The commands of the README: `make demo`, `make test` and `make bench`. Each installs
# what is missing (setup.sh), configures and builds first.
# PRESET and BUILD pick another configuration, e.g. PRESET=no-cuda BUILD=build-nocuda.
PRESET ?= default
BUILD ?= build
JOBS ?= $(shell nproc)
# The X server of make demo and make bench. -noreset: by default Xvfb resets when its
# last client disconnects and drops the connections that arrive meanwhile, so a program
# that opens the display, closes it and opens it again could fail with "bad X server
# connection". make test needs none: each test that opens a window starts its own
# (Testing/Benchmarks/own_xvfb.sh).
XVFB ?= xvfb-run -a -s "-screen 0 1280x1024x24 -noreset"

.PHONY: setup configure build demo test bench package clean test-debian13 test-forky test-package

setup:
	@./setup.sh

configure: setup
	@cmake --preset $(PRESET) > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The embedded default scene (a non-convex shell with an analytic field), 512x512,
# rendered through vtkVFRayMapper (the CUDA backend where a device is usable, OpenMP
# otherwise) and through VTK's projected tetrahedra and Bunyk ray caster, each with its
# error against the independent reference renderer. Writes vfray-demo.png and the scene
# as vfray-demo.vtu.
demo: build
	$(XVFB) $(BUILD)/Testing/Benchmarks/vfray-demo --size 512 --out vfray-demo

# Error against run time of every mapper on every scene (vfray-mappers, 256x256, about
# 10 minutes on 2 cores), then the table and the plot (bench_report.py). Writes
# $(BENCH_OUT)/mappers.csv, report.md and error_vs_time.png; fails (after writing the
# report) when an image holds a NaN or an infinity or a mapper reports an error.
BENCH_OUT ?= Testing/Benchmarks/report
BENCH_ARGS ?= --size 256
bench: build
	@mkdir -p $(BENCH_OUT)
	$(XVFB) $(BUILD)/Testing/Benchmarks/vfray-mappers $(BENCH_ARGS) \
	  --bluntfin $(CURDIR)/../shared/data/bluntfin --out $(BENCH_OUT); status=$$?; \
	  /usr/bin/python3 Testing/Benchmarks/bench_report.py $(BENCH_OUT) && exit $$status

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The Debian package of this platform (plugin/package.cmake): $(BUILD)/vfray_*.deb.
package: build
	cd $(BUILD) && cpack -G DEB > cpack.log 2>&1 || (cat cpack.log; exit 1)
	@ls -l $(BUILD)/vfray_*.deb

# The package installed with apt in a clean Debian 12 root, checked, then removed
# (Testing/Platforms/test_package.sh). As root.
test-package: package
	@Testing/Platforms/test_package.sh $(BUILD)

# The whole ctest (but the host-only label) on another Debian release, in a root of its
# own made with debootstrap and kept under VFRAY_ROOTS (Testing/Platforms/test_in_root.sh).
# As root.
test-debian13:
	@Testing/Platforms/test_in_root.sh trixie

test-forky:
	@Testing/Platforms/test_in_root.sh forky

clean:
	rm -rf $(BUILD) $(BUILD).configure.log

# Thin wrapper: the README's two commands, and the benchmarks.
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: demo test bench deps docs dem clean

deps:
	./scripts/install-deps

demo: deps
	cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
	cmake --build build -j $(JOBS)
	./scripts/demo build

test: deps
	cmake -S . -B build-test -DCMAKE_BUILD_TYPE=Debug -DBURROW_SANITIZE=ON
	cmake --build build-test -j $(JOBS)
	cd build-test && ctest --output-on-failure -j $(JOBS)

bench: deps
	cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS_RELEASE="-O3 -DNDEBUG"
	cmake --build build-bench -j $(JOBS)
	./benchmarks/run build-bench

# the DEM reference set (hours; not part of test): LIGGGHTS, every case of
# docs/dem.md, the calibration, fig. 8 with the calibrated medium, the
# reference's convergence (docs/dem-convergence.md), the plates' coefficients
# and what they predict (docs/dem-plates.md), then the robot in a DEM bed
# (docs/dem-cosim.md, docs/dem-cosim-results.md)
dem:
	./scripts/install-deps --dem
	cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
	cmake --build build -j $(JOBS)
	./scripts/dem-reference build out/dem
	./scripts/dem-convergence build out/dem-conv
	./scripts/dem-plates-reference build out/dem-plates
	./scripts/dem-cosim-reference build out/dem-cosim

docs: demo
	./build/cosim/burrow help keys --markdown > docs/scenario.md

clean:
	rm -rf build build-test build-bench

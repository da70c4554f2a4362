# .github/workflows/omnibench.yml in a project of one's own (examples/own-controller is one): build
# omnibench's Debian package once, install it, build the project against it, and run its scenario
# tests with JUnit reports that the run's summary shows. Not run here: this repository's CI has no
# GitHub runner (docs/install.md, "In one's own CI").
name: omnibench scenarios
on: [push, pull_request]
permissions:
  contents: read
  checks: write   # the JUnit report action publishes a check run
jobs:
  scenarios:
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - uses: actions/checkout@v4
      - name: omnibench, from its source, as a Debian package
        run: |
          apt-get update
          apt-get install -y git ca-certificates
          # your omnibench remote, pinned to the release your scenarios were written against
          git clone --depth 1 --branch v0.1.0 https://example.org/omnibench.git /tmp/omnibench
          cd /tmp/omnibench && bash scripts/setup.sh
          cmake --preset release -DOMNI_BUILD_TESTS=OFF -DOMNI_BUILD_BENCHMARKS=OFF
          cmake --build --preset release -j2
          cd build/release && cpack -G DEB
          apt-get install -y ./omnibench_*.deb libeigen3-dev libbox2d-dev libyaml-cpp-dev \
            liblcm-dev libglib2.0-dev libnlopt-dev libsimavr-dev libelf-dev pkg-config cmake ninja-build g++
      - name: build the project against the package
        run: |
          cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
          cmake --build build -j2
      - name: scenario tests
        run: ctest --test-dir build --output-on-failure
      - name: JUnit reports
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: build/junit/*.xml
      - name: the run folders, to see why a band failed
        if: failure()
        uses: actions/upload-artifact@v4
        with:
          name: omnibench-runs
          path: build/omnibench-runs

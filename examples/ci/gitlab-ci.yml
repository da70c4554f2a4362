# .gitlab-ci.yml in a project of one's own (examples/own-controller is one): the same as
# github-actions.yml, the JUnit reports shown in the merge request. Not run here: this repository's
# CI has no GitLab runner (docs/install.md, "In one's own CI").
scenarios:
  image: debian:12
  before_script:
    - apt-get update && apt-get install -y git ca-certificates
    # your omnibench remote, pinned to the release your scenarios were written against
    - git clone --depth 1 --branch v0.1.0 https://example.org/omnibench.git /tmp/omnibench
    - (cd /tmp/omnibench && bash scripts/setup.sh
       && cmake --preset release -DOMNI_BUILD_TESTS=OFF -DOMNI_BUILD_BENCHMARKS=OFF
       && cmake --build --preset release -j2
       && cd build/release && cpack -G DEB)
    - apt-get install -y /tmp/omnibench/build/release/omnibench_*.deb libeigen3-dev libbox2d-dev
        libyaml-cpp-dev liblcm-dev libglib2.0-dev libnlopt-dev libsimavr-dev libelf-dev pkg-config
        cmake ninja-build g++
  script:
    - cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
    - cmake --build build -j2
    - ctest --test-dir build --output-on-failure
  artifacts:
    when: always
    paths:
      - build/omnibench-runs   # the run folders, to see why a band failed
    reports:
      junit: build/junit/*.xml

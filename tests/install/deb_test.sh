#!/usr/bin/env bash
# The Debian package (ctest: install.deb, label install): cpack -G DEB from this build; its
# control fields (dependencies by Debian's package names) and its contents; apt resolving it (a
# simulated install); unpacked with dpkg -x
# into a temporary root, the omni-bench in it runs the paper's experiments from there, on the
# package's own robot and scenarios.
# Usage: deb_test.sh BUILD_DIR
set -euo pipefail
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAILED: $*"; exit 1; }

cpack --config "$build/CPackConfig.cmake" -G DEB -B "$tmp/pkg" > "$tmp/cpack.log" 2>&1 ||
  { tail -30 "$tmp/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls "$tmp"/pkg/omnibench_*.deb)
echo "package: $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libbox2d libyaml-cpp liblcm libnlopt libc6 libstdc++6 python3; do
  grep -q "\b$lib" <<< "$depends" || fail "Depends has no $lib"
done
[[ $(dpkg-deb -f "$deb" Package) == omnibench ]] || fail "the package is not named omnibench"
dpkg-deb -c "$deb" > "$tmp/contents.txt"
for f in ./usr/bin/omni-bench ./usr/bin/omni-sim ./usr/lib/libomni_core.a ./usr/include/omni/firmware/firmware_core.hpp \
         ./usr/lib/cmake/omnibench/omnibenchConfig.cmake ./usr/share/omnibench/robots/paper.yaml \
         ./usr/share/omnibench/scenarios/table2-repeatability.yaml ./usr/share/doc/omnibench/install.md; do
  grep -q " $f\$" "$tmp/contents.txt" || fail "the package has no $f"
done
echo "contents: $(wc -l < "$tmp/contents.txt") entries, every one checked is there"

# apt takes it and resolves its dependencies: a simulated install (apt-get -s changes nothing).
(cd "$tmp/pkg" && apt-get install -s "./$(basename "$deb")") > "$tmp/apt.txt" 2>&1 ||
  { cat "$tmp/apt.txt"; fail "apt-get install -s of the package"; }
grep -q "^Inst omnibench " "$tmp/apt.txt" || { cat "$tmp/apt.txt"; fail "apt would not install omnibench"; }
echo "apt: $(grep "^Inst omnibench " "$tmp/apt.txt")"

root=$tmp/root
dpkg -x "$deb" "$root"
(cd "$tmp" && "$root/usr/bin/omni-bench" paper --out "$tmp/paper" > "$tmp/paper.txt" 2>&1) ||
  { tail -20 "$tmp/paper.txt"; fail "omni-bench paper from the unpacked package"; }
[[ -f $tmp/paper/report.md ]] || fail "paper wrote no report.md"
grep -rqF "$root/usr/share/omnibench/robots/paper.yaml" "$tmp/paper" ||
  fail "the paper's runs do not name the package's robot"
echo "omni-bench paper from the unpacked package: $(tail -1 "$tmp/paper.txt")"
echo "1 passed, 0 failed"

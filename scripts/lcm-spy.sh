#!/usr/bin/env bash
# lcm-spy with omnibench's message types. Debian's lcm-spy script passes -Xincgc, which Java 17
# refuses; this starts the same program directly, with the types jar the build makes.
# Usage: scripts/lcm-spy.sh [--lcm-url=URL] [release|debug]   (default: the release build's jar;
# $OMNI_LCM_TYPES_JAR names another)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset=release
args=()
for a in "$@"; do
  case "$a" in
    release|debug|asan) preset=$a ;;
    *) args+=("$a") ;;
  esac
done
jar="${OMNI_LCM_TYPES_JAR:-${root}/build/${preset}/omni_lcmtypes.jar}"
if [[ ! -f "${jar}" ]]; then
  echo "lcm-spy.sh: ${jar} is missing: build first (bash scripts/build.sh ${preset})" >&2
  exit 2
fi
exec java -Djava.net.preferIPv4Stack=true -Xmx128m -ea \
  -cp "/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:${jar}" lcm.spy.Spy "${args[@]}"

#!/usr/bin/env bash
# The main job: builds cspz (installing missing Debian packages), installs its Python module, and
# runs it end to end on the default 6-joint inchworm: sample, compress, info, plan the default
# climbing step on the compressed map and on the raw data, and write out/main/report.md with a
# picture of the motion.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
source scripts/release-flags.sh
cmake -S . -B build/release -G Ninja "${release_flags[@]}" >/dev/null
cmake --build build/release -j "$(nproc)" --target cspz cspz_python
# The Python module into the system Python's site directory (doc/python.md), so that
# `python3 -c "import cspz"` works from any directory; stripped (3 MB instead of 108 MB with the
# debug information of RelWithDebInfo).
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
"${sudo_cmd[@]}" cmake --install build/release --component python --strip >/dev/null
tool=build/release/tools/cspz/cspz
"$tool" --version

out=out/main
rm -rf "$out"
mkdir -p "$out"
raw="$out/raw.h5"
map="$out/map.cspz"
steps="$out/steps.txt"
: >"$steps"

# step NAME CMD...: runs CMD with its stdout in $out/NAME.out, noting the command and its time in
# steps.txt; a failing step stops the job with its status and message.
step() {
  local name=$1
  shift
  echo "\$ ${*/#$tool/cspz}" | tee -a "$steps"
  local start=$SECONDS rc=0
  "$@" >"$out/$name.out" 2>"$out/$name.err" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "  failed with status $rc: $(head -n1 "$out/$name.err")" | tee -a "$steps" >&2
    exit "$rc"
  fi
  echo "  ok ($((SECONDS - start)) s)" | tee -a "$steps"
}

# 1. Sample the default 6-joint inchworm (19 samples per joint, tau1) into raw HDF5.
step sample "$tool" sample --robot inchworm --dof 6 -o "$raw"
# 2. Compress at a guaranteed normalised maximum error of 1e-3. The sampled torque is defined at
#    forbidden configurations too (the raw file says so), so compress codes those values as they
#    are by default, and the mask is coded losslessly. The field codec is the default (auto: the
#    tensor train, about 1.2 kB, answers a point query from its cores without decoding). The
#    mask's default layout (doc/mask.md, "Tiles") cuts it into tiles of 4^6 voxels, each decoded
#    alone: a planner's is-free read decodes one tile.
step compress "$tool" compress "$raw" --max-error 1e-3 -o "$map"
# 3. Describe the compressed file.
step info "$tool" info "$map"
cp "$out/info.out" "$out/info.txt"
# 4. Plan the default climbing step on the compressed map, compared with the raw data.
step plan "$tool" plan "$map" --compare "$raw" --json
cp "$out/plan.out" "$out/plan.json"
# 5. The report, with the planned motion drawn as robot poses.
step motion "$tool" experiment motion "$out/plan.json" --out "$out"

cat "$out/info.txt"
python3 - "$out/plan.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1])).get("compare", {})
print("plan on restored vs raw: identical=%s, cost raw %.6g, restored %.6g, relative difference %.3g"
      % (c.get("identical"), c.get("cost_raw", float("nan")), c.get("cost_restored", float("nan")),
         c.get("cost_relative_difference", float("nan"))))
PY
echo "report: $out/report.md"

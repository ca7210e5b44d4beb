#!/usr/bin/env bash
# The main job: builds cspz (installing missing Debian packages) and runs it end to end on the
# default 6-joint inchworm: sample, compress, info, plan the default climbing step on the
# compressed map and on the raw data, and write out/main/report.md with a picture of the motion.
#
# A step whose subcommand (or file support) is not in this build yet is recorded as pending in
# the report and the job goes on; a step that exists and fails stops the job with its status.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build/release -j "$(nproc)" --target cspz
tool=build/release/tools/cspz/cspz
"$tool" --version
"$tool" --help

out=out/main
rm -rf "$out"
mkdir -p "$out"
raw="$out/raw.h5"
map="$out/map.cspz"
steps="$out/steps.txt"
: >"$steps"

# Whether `cspz --help` lists the subcommand.
has() { "$tool" --help | grep -qE "^  $1 "; }

# step NAME CMD...: runs CMD, keeping its stdout in $out/NAME.out and stderr in $out/NAME.err.
# Returns 0 on success, 1 when pending (not in this build), exits the job on a real failure.
step() {
  local name=$1
  shift
  echo "\$ ${*/#$tool/cspz}" >>"$steps"
  local start=$SECONDS rc=0
  "$@" >"$out/$name.out" 2>"$out/$name.err" || rc=$?
  if [ "$rc" -eq 0 ]; then
    echo "  ok ($((SECONDS - start)) s)" >>"$steps"
    return 0
  fi
  if grep -q "not yet supported\|not in this build" "$out/$name.err"; then
    echo "  pending: $(head -n1 "$out/$name.err")" >>"$steps"
    return 1
  fi
  echo "  failed with status $rc: $(head -n1 "$out/$name.err")" >>"$steps"
  cat "$steps" "$out/$name.err" >&2
  exit "$rc"
}

pending() { echo "\$ cspz $1: pending (not in this build)" >>"$steps"; }

# 1. Sample the default 6-joint inchworm (19 samples per joint, tau1) into raw HDF5.
sampled=0
if has sample; then
  step sample "$tool" sample --robot inchworm --dof 6 -o "$raw" && sampled=1
else
  pending "sample --robot inchworm --dof 6 -o $raw"
fi

# 2. Compress it at a guaranteed normalised maximum error of 1e-3.
compressed=0
if [ "$sampled" -eq 1 ] && has compress; then
  step compress "$tool" compress "$raw" --max-error 1e-3 -o "$map" && compressed=1
else
  pending "compress $raw --max-error 1e-3 -o $map"
fi

# 3. Describe the compressed file.
if [ "$compressed" -eq 1 ] && has info; then
  step info "$tool" info "$map" && cp "$out/info.out" "$out/info.txt"
else
  pending "info $map"
fi

# 4. Plan the default climbing step on the compressed map, compared with the raw data.
# While plan cannot read .cspz files yet, the raw data alone is planned on, for the picture.
planned=0
if [ "$compressed" -eq 1 ] && step plan "$tool" plan "$map" --compare "$raw" --json; then
  planned=1
elif [ "$sampled" -eq 1 ]; then
  step plan "$tool" plan "$raw" --json && planned=1
else
  pending "plan $map --compare $raw --json"
fi

# 5. The report, with the planned motion drawn as robot poses.
if [ "$planned" -eq 1 ]; then
  cp "$out/plan.out" "$out/plan.json"
  step motion "$tool" experiment motion "$out/plan.json" --out "$out"
else
  pending "experiment motion $out/plan.json --out $out"
  {
    echo "# cspz main job"
    echo
    echo "Pending: the end-to-end run needs subcommands not yet in this build."
    echo
    echo '```'
    cat "$steps"
    echo '```'
  } >"$out/report.md"
fi
cat "$steps"
echo "report: $out/report.md"

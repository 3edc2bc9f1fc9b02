#!/bin/sh
# gltf_validate.sh TOOL_DIR WORK_DIR FILE... — runs tools/gltf-validate/validate.mjs
# over FILEs from a copy of TOOL_DIR in WORK_DIR (npm ci there when its
# node_modules is missing). Exit 77 (CTest: skipped) without node or npm.
set -eu
tool_dir=$1
work_dir=$2
shift 2
for cmd in node npm; do
  if ! command -v "$cmd" >/dev/null 2>&1; then
    echo "SKIP: $cmd is not installed; the glTF validator needs Node.js and npm" >&2
    exit 77
  fi
done
mkdir -p "$work_dir"
# A changed lock file means a fresh install.
if ! cmp -s "$tool_dir/package-lock.json" "$work_dir/package-lock.json"; then
  rm -rf "$work_dir/node_modules"
fi
cp "$tool_dir/package.json" "$tool_dir/package-lock.json" "$tool_dir/validate.mjs" "$work_dir/"
if [ ! -d "$work_dir/node_modules" ]; then
  (cd "$work_dir" && npm ci --no-audit --no-fund) || {
    echo "FAIL: npm ci in $work_dir failed (is the npm registry reachable?)" >&2
    exit 1
  }
fi
exec node "$work_dir/validate.mjs" "$@"

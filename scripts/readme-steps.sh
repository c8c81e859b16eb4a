#!/usr/bin/env bash
# Runs the README's step-by-step block — the ```sh block after the line "<!-- readme-steps -->" — as
# written, line by line, in an empty folder with the build's armcal first on PATH, as a new user
# would paste it. Fails (exit 1) when any command in it fails. Used by the CTest test readme_steps.
#   scripts/readme-steps.sh BIN_DIR README.md [WORK_DIR]     (default WORK_DIR: a fresh temporary folder)
set -euo pipefail
bin="$(cd "$1" && pwd)"
readme="$2"
block="$(awk '/<!-- readme-steps -->/ {f = 1; next} f && /^```sh/ {b = 1; next} b && /^```/ {exit} b {print}' "$readme")"
if [ -z "$block" ]; then
  echo "readme-steps: no \`\`\`sh block after <!-- readme-steps --> in $readme" >&2
  exit 1
fi
if [ $# -ge 3 ]; then
  work="$3"
  mkdir -p "$work"
else
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
fi
if [ -n "$(ls -A "$work")" ]; then
  echo "readme-steps: $work is not empty" >&2
  exit 1
fi
cd "$work"
export PATH="$bin:$PATH"
[ "$(command -v armcal)" = "$bin/armcal" ] || { echo "readme-steps: armcal is not $bin/armcal" >&2; exit 1; }
# -x: every command is echoed before it runs, so a failure names its line.
if ! bash -euo pipefail -x -c "$block"; then
  echo "readme-steps: a command of the README's step-by-step block failed (above)" >&2
  exit 1
fi
echo "readme-steps: every command of the block ran (in $work)"

#!/usr/bin/env bash
# Regenerates the command part of docs/reference.md from every command's --help.
# Usage: scripts/gen-reference.sh [path/to/armcal [OUT]]   (defaults: build/bin/armcal, docs/reference.md)
# tests/cli (DocsReference.IsUpToDate) regenerates it into a scratch file and compares.
set -euo pipefail
exe=${1:-build/bin/armcal}
here=$(cd "$(dirname "$0")/.." && pwd)
out=${2:-$here/docs/reference.md}
head_file="$here/docs/reference_head.md"
# The command list: a command's line starts with two blanks; a wrapped description continues on
# lines indented further (help_formatter.hpp).
cmds=$("$exe" --help | awk '/^(SUBCOMMANDS|Subcommands):/{on=1;next} on && /^  [^ ]/ {print $1}')
tmp=$(mktemp)
{
  cat "$head_file"
  echo
  echo "## Commands"
  echo
  echo "Generated from \`armcal <command> --help\` by \`scripts/gen-reference.sh\`; the text below is"
  echo "exactly what each command prints."
  echo
  echo "| command | what it does |"
  echo "|---|---|"
  "$exe" --help | awk '
    function row() { if (c != "") printf "| [`%s`](#armcal-%s) | %s |\n", c, c, d }
    /^(SUBCOMMANDS|Subcommands):/ {on=1; next}
    on && /^  [^ ]/ {row(); c=$1; $1=""; sub(/^ +/, ""); d=$0; next}
    on && /^   / {sub(/^ +/, ""); d=d " " $0}
    END {row()}'
  echo
  for c in $cmds; do
    echo "### armcal $c"
    echo
    echo '```'
    "$exe" "$c" --help | sed "s|$exe|armcal|g"
    echo '```'
    echo
  done
} > "$tmp"
mv "$tmp" "$out"
echo "wrote $out ($(echo "$cmds" | wc -w) commands)"

#!/usr/bin/env bash
# Regenerate the key tables of docs/case-format.md from the schema (granrt keys --markdown).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/build/app/granrt}"
doc="$here/docs/case-format.md"
tmp="$(mktemp)"
sed '/<!-- BEGIN KEYS -->/q' "$doc" > "$tmp"
"$bin" keys --markdown >> "$tmp"
echo "<!-- END KEYS -->" >> "$tmp"
sed -n '/<!-- END KEYS -->/,$p' "$doc" | tail -n +2 >> "$tmp"
mv "$tmp" "$doc"
echo "updated $doc"

#!/usr/bin/env bash
# Regenerate config/default.yaml and docs/parameters.md from the parameter registry.
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${1:-build/app/handover-studio}
"$exe" params save config/default.yaml
{
  sed -n '1,/^$/p' docs/parameters.md | sed '$d'
  sed -n '/^$/,/^| name/p' docs/parameters.md | sed '$d'
  "$exe" params list --markdown
} > docs/parameters.md.new
mv docs/parameters.md.new docs/parameters.md

#!/usr/bin/env bash
# three.js for the view pages (docs/viewer.md): the build embeds third_party/three/, a copy of the
# files the pages use from the npm package pinned by viewer/web/package-lock.json.
#   scripts/vendor_three.sh          copy them from viewer/web/node_modules (after npm ci) and
#                                    record their SHA-256 in third_party/three/SHA256SUMS
#   scripts/vendor_three.sh --check  the vendored copy matches SHA256SUMS, and, where npm ci has
#                                    run, matches the installed package byte for byte
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
vendor=$root/third_party/three
package=$root/viewer/web/node_modules/three
files=(build/three.core.min.js build/three.module.min.js examples/jsm/controls/OrbitControls.js LICENSE)

if [[ "${1:-}" == "--check" ]]; then
  (cd "$vendor" && sha256sum --quiet -c SHA256SUMS) ||
    { echo "error: third_party/three: the vendored files do not match SHA256SUMS" >&2; exit 1; }
  if [[ -d $package ]]; then
    for f in "${files[@]}"; do
      cmp -s "$package/$f" "$vendor/$(basename "$f")" ||
        { echo "error: third_party/three/$(basename "$f") differs from viewer/web/node_modules/three/$f (run scripts/vendor_three.sh)" >&2; exit 1; }
    done
  fi
  exit 0
fi

[[ -d $package ]] || { echo "error: $package is missing: run 'npm ci' in viewer/web first" >&2; exit 1; }
version=$(sed -n 's/^  "version": "\(.*\)",$/\1/p' "$package/package.json")
for f in "${files[@]}"; do cp "$package/$f" "$vendor/$(basename "$f")"; done
printf '%s\n' "$version" >"$vendor/VERSION"
(cd "$vendor" && sha256sum three.core.min.js three.module.min.js OrbitControls.js LICENSE VERSION >SHA256SUMS)
echo "vendored three $version into third_party/three"

#!/usr/bin/env bash
# Install the Debian packages listed in deps/debian-packages.txt that are missing.
# Called by `make demo` and `make test`; safe to run repeatedly.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
list="$here/deps/debian-packages.txt"
mapfile -t pkgs < <(grep -vE '^\s*(#|$)' "$list" | awk '{print $1}')
missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-deps: all ${#pkgs[@]} Debian packages present"
  exit 0
fi
echo "setup-deps: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

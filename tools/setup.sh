#!/usr/bin/env bash
# One-command setup on Debian 12: installs the missing Debian packages (as root
# or through sudo) and makes .venv with the pinned test tools.  Idempotent and
# fast when everything is there.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(qgis python3-qgis qgis-providers python3-gdal python3-pyproj python3-numpy
          python3-exifread python3-venv pyqt5-dev-tools qttools5-dev-tools)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then sudo=(); else sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

stamp=.venv/.requirements-test.txt
if [ ! -x .venv/bin/python ] || ! cmp -s requirements-test.txt "$stamp"; then
  echo "setup: creating .venv with the test tools"
  /usr/bin/python3 -m venv --system-site-packages .venv
  .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements-test.txt
  cp requirements-test.txt "$stamp"
fi

# PyQt6 in a venv of its own, for the Qt 6 name check (tests/test_qt6.py);
# left out where DIRECTGEO_NO_QT6_VENV is set (the newer-QGIS roots: the host
# checks it once).
stamp6=.venv-qt6/.requirements-qt6.txt
if [ -z "${DIRECTGEO_NO_QT6_VENV:-}" ] && { [ ! -x .venv-qt6/bin/python ] \
    || ! cmp -s requirements-qt6.txt "$stamp6"; }; then
  echo "setup: creating .venv-qt6 with PyQt6"
  /usr/bin/python3 -m venv .venv-qt6
  .venv-qt6/bin/python -m pip install --quiet --disable-pip-version-check -r requirements-qt6.txt
  cp requirements-qt6.txt "$stamp6"
fi

# qgis_process and the tests find the plugin as "directgeo" in this folder.
mkdir -p .build/plugins
ln -sfn ../.. .build/plugins/directgeo

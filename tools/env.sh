# Environment for headless QGIS runs, sourced by the Makefile's recipes.
# pyproj inside a venv does not find Debian's PROJ database by itself.
export PROJ_DATA=/usr/share/proj PROJ_LIB=/usr/share/proj
export QT_QPA_PLATFORM=offscreen
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
# A throw-away QGIS profile: never touch the user's.
export QGIS_CUSTOM_CONFIG_PATH="$(mktemp -d -t directgeo-qgis-XXXXXX)"
export QGIS_PLUGINPATH="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/.build/plugins"

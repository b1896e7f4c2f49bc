#!/usr/bin/env bash
# Run the test suite on a newer QGIS from Debian's packages, in a Debian root
# filesystem this script builds with debootstrap and keeps for the next run:
#
#   tools/qgis_root.sh trixie [make target…]   # QGIS 3.40 LTR (Python 3.13)
#   tools/qgis_root.sh sid    [make target…]   # QGIS 3.44     (Python 3.14)
#
# The root lives outside the clone (DIRECTGEO_ROOTS, default ~/.cache/directgeo)
# and is reused only when complete: a stamp written last, keyed on the suite
# and the package list.  It tests its own copy of the working tree
# (uncommitted changes included; .venv, .build, .venv-bench and dist left
# out), with ../shared bound read-only beside it when present.  Every mount is
# undone on exit, however the script ends, before anything is deleted.
# Needs root (debootstrap, mount, chroot); says so first when it cannot.
set -euo pipefail

suite=${1:?usage: tools/qgis_root.sh trixie|sid [make target...]}
shift
targets=("${@:-test}")
here=$(cd "$(dirname "$0")/.." && pwd)
roots=${DIRECTGEO_ROOTS:-$HOME/.cache/directgeo}
root="$roots/rootfs-$suite"
mirror=${DIRECTGEO_DEBIAN_MIRROR:-http://deb.debian.org/debian}
packages=(qgis python3-qgis qgis-providers python3-gdal python3-pyproj python3-numpy
          python3-exifread python3-venv python3-pip make ca-certificates
          pyqt5-dev-tools qttools5-dev-tools)
stamp_value="$suite ${packages[*]}"

say() { echo "qgis_root($suite): $*"; }
die() { say "$*" >&2; exit 2; }

# -- preflight: say clearly what is missing, before starting anything ----------
[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, mount and chroot); run as root or skip it"
case "$suite" in trixie|sid) ;; *) die "unknown suite '$suite' (trixie or sid)";; esac
if ! command -v debootstrap >/dev/null; then
  say "installing debootstrap"
  apt-get update -qq -o Acquire::Retries=5 && apt-get install -y -qq debootstrap >/dev/null \
    || die "cannot install debootstrap from Debian's registry"
fi
for tool in mount umount findmnt chroot tar; do
  command -v "$tool" >/dev/null || die "'$tool' is not available"
done

unmount_all() {
  # Deepest first; -l as a last resort so nothing stays bound under $root.
  local targets
  targets=$(findmnt -rn -o TARGET | awk -v r="$root" 'index($0, r "/") == 1 || $0 == r' \
            | sort -r || true)
  for t in $targets; do umount "$t" 2>/dev/null || umount -l "$t" 2>/dev/null || true; done
  if findmnt -rn -o TARGET | awk -v r="$root" 'index($0, r "/") == 1 { f = 1 } END { exit !f }'
  then
    say "could not unmount everything under $root" >&2
    return 1
  fi
}
trap 'unmount_all' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
unmount_all  # what a killed run may have left bound

mount_all() {
  mount -t proc proc "$root/proc"
  mount -t sysfs sys "$root/sys"
  mount --bind /dev "$root/dev"
  mount --bind /dev/pts "$root/dev/pts"
}

in_root() {
  chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 \
    DEBIAN_FRONTEND=noninteractive "$@"
}

# -- the root filesystem, built once ---------------------------------------------
if [ ! -f "$root/.directgeo-stamp" ] || [ "$(cat "$root/.directgeo-stamp")" != "$stamp_value" ]; then
  unmount_all
  if [ -e "$root" ]; then
    say "removing an incomplete or outdated root"
    rm -rf --one-file-system "$root"
  fi
  mkdir -p "$roots"
  say "debootstrap $suite (about a minute)"
  debootstrap --variant=minbase "$suite" "$root" "$mirror" >"$roots/debootstrap-$suite.log" 2>&1 \
    || die "debootstrap failed (see $roots/debootstrap-$suite.log)"
  mkdir -p "$root/etc/apt/apt.conf.d"
  echo 'Acquire::Retries "5";' >"$root/etc/apt/apt.conf.d/80directgeo-retries"
  # sid's Release file may be past its Valid-Until on a mirror snapshot.
  [ "$suite" = sid ] && echo 'Acquire::Check-Valid-Until "false";' \
    >"$root/etc/apt/apt.conf.d/80directgeo-valid-until"
  cp -L /etc/resolv.conf "$root/etc/resolv.conf"
  mount_all
  say "installing QGIS and the test tools (a few minutes)"
  in_root apt-get update -qq || die "apt-get update failed inside the root (registry unreachable?)"
  in_root apt-get install -y -qq --no-install-recommends "${packages[@]}" \
    >"$roots/apt-$suite.log" 2>&1 || die "apt-get install failed (see $roots/apt-$suite.log)"
  in_root apt-get clean
  unmount_all
  echo "$stamp_value" >"$root/.directgeo-stamp"
fi

# pip inside needs the machine's extra CA certificates.
if compgen -G "/usr/local/share/ca-certificates/*.crt" >/dev/null; then
  mkdir -p "$root/usr/local/share/ca-certificates"
  cp /usr/local/share/ca-certificates/*.crt "$root/usr/local/share/ca-certificates/"
fi

# -- a fresh copy of the working tree, tested there --------------------------------
rm -rf --one-file-system "$root/build"
mkdir -p "$root/build/src"
tar -C "$here" --exclude=./.git --exclude=./.venv --exclude=./.venv-bench --exclude=./.venv-qt6 \
    --exclude=./.venv-orthority \
    --exclude=./.build \
    --exclude=./dist --exclude=./.hypothesis --exclude=./demo_output -cf - . \
  | tar -C "$root/build/src" -xf -
mount_all
in_root update-ca-certificates >/dev/null 2>&1 || true
if [ -d "$here/../shared" ]; then
  mkdir -p "$root/build/shared"
  mount --bind "$here/../shared" "$root/build/shared"
  mount -o remount,bind,ro "$root/build/shared"
fi
version=$(in_root dpkg-query -W -f='${Version}' qgis)
say "QGIS $version: make ${targets[*]}"
set +e
in_root bash -c "cd /build/src && DIRECTGEO_NO_QT6_VENV=1 make $(printf '%q ' "${targets[@]}")"
status=$?
set -e
say "make ${targets[*]} exited $status on QGIS $version"
exit "$status"

#!/bin/sh
# A base for the Dockerfile's `ARG BASE` made without any image registry: mmdebstrap builds a minimal Debian
# bookworm (python3 3.11 and its venv module) from this machine's Debian mirror, and buildah stores it as a local
# image. The machine's certificate authorities and pip config are copied into this base, so that pip inside the
# build reaches the package index as this machine does; the Dockerfile itself copies nothing of the machine.
#   IMAGE=$(sh docker/base.sh)    # prints the image's name: localhost/stabdb-base:<hash of its recipe>
#   buildah bud --isolation=chroot --format docker --build-arg BASE="$IMAGE" -t stabdb .
#   sh docker/base.sh --tar       # makes only the root file system's tarball, prints its path (no buildah needed):
#                                 # `docker import PATH stabdb-base` gives a Docker engine the same base
# The tarball is kept in STABDB_BASE_CACHE (/var/cache/stabdb-container) under the same hash, so a second call
# (or a call after `buildah rmi`) makes nothing again. Needs root, mmdebstrap and buildah (Debian packages).
set -eu
CACHE=${STABDB_BASE_CACHE:-/var/cache/stabdb-container}
SOURCES=${STABDB_BASE_SOURCES:-/etc/apt/sources.list.d/debian.sources}  # this machine's Debian mirror
[ -f "$SOURCES" ] || SOURCES=/etc/apt/sources.list
CA=${STABDB_BASE_CA:-/etc/ssl/certs/ca-certificates.crt}
PIPCONF=${STABDB_BASE_PIP_CONF:-/etc/pip.conf}
PACKAGES=python3,python3-venv,passwd
SELF=$(readlink -f "$0")

# The recipe: this script, the mirror list, apt's own options here, the CA bundle and the pip config.
recipe() {
  cat "$SELF" "$SOURCES"
  cat /etc/apt/apt.conf.d/* 2>/dev/null || true
  cat "$CA" 2>/dev/null || true
  cat "$PIPCONF" 2>/dev/null || true
}
HASH=$(recipe | sha256sum | cut -c1-16)
IMAGE=localhost/stabdb-base:$HASH
TAR=$CACHE/base-$HASH.tar

make_tar() {
  [ -s "$TAR" ] && return 0
  echo "making the base $IMAGE with mmdebstrap (about a minute)" >&2
  t0=$(date +%s)
  set -- --variant=minbase --include="$PACKAGES" --quiet
  for opt in /etc/apt/apt.conf.d/*; do [ -f "$opt" ] && set -- "$@" --aptopt="$opt"; done
  # no docs, manuals or translations in the image (the copyright files stay)
  set -- "$@" --dpkgopt='path-exclude=/usr/share/doc/*' --dpkgopt='path-include=/usr/share/doc/*/copyright' \
    --dpkgopt='path-exclude=/usr/share/man/*' --dpkgopt='path-exclude=/usr/share/info/*' \
    --dpkgopt='path-exclude=/usr/share/locale/*' --dpkgopt='path-include=/usr/share/locale/locale.alias'
  set -- "$@" --customize-hook='mkdir -p "$1/etc/ssl/certs"'
  [ -f "$CA" ] && set -- "$@" --customize-hook="cp '$CA' \"\$1/etc/ssl/certs/ca-certificates.crt\""
  [ -f "$PIPCONF" ] && set -- "$@" --customize-hook="cp '$PIPCONF' \"\$1/etc/pip.conf\""
  set -- "$@" --customize-hook='rm -rf "$1"/var/lib/apt/lists/* "$1"/var/cache/apt/* "$1"/var/log/*.log'
  mmdebstrap "$@" bookworm "$CACHE/part-$HASH.tar" "$SOURCES"  # .tar: mmdebstrap writes a tarball
  mv "$CACHE/part-$HASH.tar" "$TAR"
  echo "mmdebstrap took $(( $(date +%s) - t0 )) s" >&2
  find "$CACHE" -maxdepth 1 -name 'base-*.tar' ! -name "base-$HASH.tar" -delete  # older recipes
}

mkdir -p "$CACHE"
exec 9>"$CACHE/lock"
flock 9  # another run making the same base waits for it, then finds it made
if [ "${1:-}" = "--tar" ]; then
  make_tar
  echo "$TAR"
  exit 0
fi
if ! buildah inspect --type image "$IMAGE" >/dev/null 2>&1; then
  make_tar
  ctr=$(buildah from scratch)
  buildah add --quiet "$ctr" "$TAR" / >/dev/null
  buildah config --env LANG=C.UTF-8 --cmd /bin/sh "$ctr"
  buildah commit --quiet --rm "$ctr" "$IMAGE" >/dev/null
  for old in $(buildah images --format '{{.Name}}:{{.Tag}}' | grep '^localhost/stabdb-base:' | grep -v ":$HASH\$"); do
    buildah rmi "$old" >/dev/null 2>&1 || true  # older recipes' bases (kept while an image still uses one)
  done
fi
echo "$IMAGE"

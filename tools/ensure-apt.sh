#!/bin/sh
# ensure-apt.sh PKG...: install the Debian packages that dpkg does not already report as
# installed. Idempotent: with everything present it does nothing (no network, ~0.1 s).
# Runs `apt-get update` at most once per call, and only when something is missing.
# Needs root (or sudo) only when it has something to install.
set -eu

missing=""
for pkg in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $pkg"
    fi
done

[ -z "$missing" ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
        SUDO="sudo -n"
    else
        echo "ensure-apt.sh: missing packages:$missing (and not root)" >&2
        exit 1
    fi
else
    SUDO=""
fi

echo "ensure-apt.sh: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
# Lock against concurrent callers (parallel pytest workers, make -j).
LOCK=/tmp/symgen-ensure-apt.lock
(
    if command -v flock >/dev/null 2>&1; then flock 9; fi
    # Re-check under the lock: another caller may have installed them meanwhile.
    still=""
    for pkg in $missing; do
        if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
            still="$still $pkg"
        fi
    done
    [ -z "$still" ] && exit 0
    # Update the package lists once, then install; if install fails on stale lists,
    # update once more and retry.
    if ! $SUDO apt-get install -y -q --no-install-recommends $still >/dev/null 2>&1; then
        $SUDO apt-get update -q >/dev/null
        $SUDO apt-get install -y -q --no-install-recommends $still >/dev/null
    fi
) 9>"$LOCK"

#!/usr/bin/env bash
# The systemd units in config/systemd/: each one passes `systemd-analyze verify` with
# its binaries pointed at this build, restarts on failure, and bounds its restarts.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin="${BUILD_DIR:?}/bin"
command -v systemd-analyze >/dev/null || { echo "SKIP: systemd-analyze not installed"; exit 0; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
status=0
for unit in "$root"/config/systemd/*.service; do
  name="$(basename "$unit")"
  sed -e "s#/opt/mtrf/bin#$bin#g" -e 's/^User=mtrf/User=root/' -e 's/^Group=mtrf/Group=root/' \
    "$unit" >"$tmp/$name"
  for key in 'Restart=on-failure' 'StartLimitBurst=' 'StartLimitIntervalSec='; do
    case "$name" in mtrf-can.service) continue ;; esac  # a oneshot that configures the CAN links
    grep -q "^$key" "$unit" || { echo "FAIL: $name has no $key"; status=1; }
  done
done
# The controller tells systemd it runs and is pinged while its RT loop runs (service_notify.hpp).
for key in 'Type=notify' 'WatchdogSec=' 'NotifyAccess=main'; do
  grep -q "^$key" "$root/config/systemd/mtrf-rt-controller.service" ||
    { echo "FAIL: mtrf-rt-controller.service has no $key"; status=1; }
done
# mtrf-rt-controller requires mtrf-can: verify them together.
if ! out="$(cd "$tmp" && systemd-analyze verify ./*.service 2>&1)" || [ -n "$out" ]; then
  echo "FAIL: systemd-analyze verify:"; echo "$out"; status=1
fi
[ "$status" -eq 0 ] && echo "PASS: $(ls "$tmp" | wc -l) units verify clean"
exit "$status"

#!/usr/bin/env bash
# usage: check_config_test.sh RT_CONTROLLER ROBOT_YAML EXPECTED_EXIT_CODE EXPECTED_TEXT
# `rt_controller --robot ROBOT_YAML --check-config` must exit with EXPECTED_EXIT_CODE and print
# EXPECTED_TEXT (stdout or stderr).
set -uo pipefail
out="$("$1" --robot "$2" --check-config 2>&1)"
rc=$?
echo "$out"
if [ "$rc" -ne "$3" ]; then echo "FAIL: exit code $rc, expected $3"; exit 1; fi
if ! grep -qF -- "$4" <<<"$out"; then echo "FAIL: output lacks '$4'"; exit 1; fi
echo "PASS: exit $rc and '$4' printed"

#!/bin/sh
# Regenerates the *.golden texts: the configuration `phm reproduce --print-config` prints for each
# *.json input here. The committed goldens were written by main at 8cf8110, before the dynamics and
# pipeline structs got their field tables; tests/pipeline/config_golden_test.cpp proves the
# table-driven writer prints the same bytes. Usage: make_golden.sh <path of the phm binary>
set -eu
cd "$(dirname "$0")"
for f in *.json; do "$1" reproduce --config "$f" --print-config > "${f%.json}.golden"; done

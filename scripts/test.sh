#!/usr/bin/env bash
# Set up a fresh machine for the tests and run them:
#   system packages (a C compiler, pdflatex, node for the JavaScript backend, chromium for the `ikgen view`
#   pages) when missing, then ikgen with its test extras, then pytest on every core.
set -euo pipefail
cd "$(dirname "$0")/.."
need=()
command -v cc >/dev/null 2>&1 || need+=(gcc libc6-dev)
command -v g++ >/dev/null 2>&1 || need+=(g++)
command -v pdflatex >/dev/null 2>&1 || need+=(texlive-latex-base)  # amsmath, amssymb, geometry: all in it
command -v node >/dev/null 2>&1 || need+=(nodejs)  # runs the generated <name>_ik.js
command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 || need+=(chromium)  # headless, for the view pages
if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
  else
    echo "scripts/test.sh: please install: ${need[*]} (e.g. sudo apt-get install ${need[*]})" >&2
    exit 1
  fi
fi
python3 -m pip install -q --disable-pip-version-check -e ".[test]"
# one worker per core (pytest-xdist); the workers share derived plans through tests/conftest.py's cache
python3 -m pytest -q -n auto "$@"

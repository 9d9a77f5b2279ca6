#!/bin/sh
# Creates the Python environment VENV_DIR for what Debian does not package
# (cmake/python-requirements.txt: Optuna), on top of Debian's Python so that
# its packages (matplotlib, psycopg2) stay visible. Does nothing when the
# environment already holds these requirements.
set -eu
venv=${1:?usage: install-venv.sh VENV_DIR}
here=$(dirname "$0")
req="$here/python-requirements.txt"
stamp="$venv/.mrca-requirements"
if [ -x "$venv/bin/python3" ] && cmp -s "$req" "$stamp"; then exit 0; fi
python=/usr/bin/python3
[ -x "$python" ] || python=python3
echo "mrca: creating the Python environment $venv ($(grep -v '^#' "$req" | tr '\n' ' '))"
"$python" -m venv --system-site-packages "$venv"
"$venv/bin/python3" -m pip install -q --disable-pip-version-check -r "$req"
cp "$req" "$stamp"

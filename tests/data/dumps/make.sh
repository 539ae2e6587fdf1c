#!/bin/sh
# Write stabdb-REVISION.jsonl with the StabDB release whose head was REVISION (its own code, exporter and
# migrations, from git), the store filled with tests/helpers/revisions.py's data for that revision.
#   sh tests/data/dumps/make.sh 5db7a7c 0003    # the last commit at 0003
#   sh tests/data/dumps/make.sh 3624a8a 0008    # the last commit at 0008
set -e
commit=$1; revision=$2
here=$(cd "$(dirname "$0")/../../.." && pwd)
python=${PYTHON:-python}
old=$(mktemp -d)
git -C "$here" archive "$commit" | tar -x -C "$old"
export STABDB_DATABASE_URL="sqlite:///$old/store.sqlite3"
(cd "$old" && PYTHONPATH="$old" "$python" -m app.cli_entry db upgrade)
(cd "$here" && PYTHONPATH="$here" "$python" -c "
from sqlalchemy import create_engine
from tests.helpers.revisions import fill
with create_engine('$STABDB_DATABASE_URL').begin() as conn:
    conn.exec_driver_sql('PRAGMA foreign_keys=ON')
    fill(conn, '$revision', '$revision')
")
(cd "$old" && PYTHONPATH="$old" "$python" -m app.cli_entry export --all -o "$here/tests/data/dumps/stabdb-$revision.jsonl")
rm -rf "$old"

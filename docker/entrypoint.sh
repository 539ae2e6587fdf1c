#!/bin/sh
# The container's start (Dockerfile ENTRYPOINT; tests/test_entrypoint.py runs it without Docker):
# migrate the store, seed it (idempotent: a seeded store is left as it is; STABDB_SEED=false skips it), make the
# first admin key (STABDB_BOOTSTRAP_ADMIN_KEY_FILE, or a new key printed once), then become the server: `exec`, so
# the server is this process, PID 1 in the container, and `docker stop`'s SIGTERM reaches it directly.
set -eu
stabdb db upgrade
if [ "${STABDB_SEED:-true}" = "true" ]; then
  stabdb seed
fi
stabdb keys bootstrap
exec stabdb serve --host "${STABDB_HOST:-0.0.0.0}" --port "${STABDB_PORT:-8000}" --workers "${STABDB_WORKERS:-1}" "$@"

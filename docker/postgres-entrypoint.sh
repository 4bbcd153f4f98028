#!/bin/sh
# First start: initdb into the volume with the user and password from the environment; every
# start: postgres listening on all addresses of the container, password (scram) logins only.
set -eu
bin=/usr/lib/postgresql/15/bin
: "${POSTGRES_USER:=pitwall}" "${POSTGRES_DB:=pitwall}"
if [ -z "${POSTGRES_PASSWORD:-}" ]; then
  echo "postgres-entrypoint: set POSTGRES_PASSWORD" >&2
  exit 2
fi
if [ ! -s "$PGDATA/PG_VERSION" ]; then
  pwfile=$(mktemp)
  printf '%s\n' "$POSTGRES_PASSWORD" > "$pwfile"
  "$bin/initdb" -D "$PGDATA" -U "$POSTGRES_USER" --pwfile="$pwfile" -A scram-sha-256 -E UTF8 \
    --locale=C.UTF-8
  rm -f "$pwfile"
  echo "host all all 0.0.0.0/0 scram-sha-256" >> "$PGDATA/pg_hba.conf"
  echo "host all all ::/0 scram-sha-256" >> "$PGDATA/pg_hba.conf"
  "$bin/postgres" --single -D "$PGDATA" -j postgres <<SQL
CREATE DATABASE "$POSTGRES_DB" OWNER "$POSTGRES_USER";
SQL
fi
exec "$bin/postgres" -D "$PGDATA" -c listen_addresses='*' -k /tmp

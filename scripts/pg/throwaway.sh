#!/usr/bin/env bash
# Starts a throwaway PostgreSQL cluster for the store's tests and prints its
# URL (user `postgres`, a random password, 127.0.0.1 only).
#
#   scripts/pg/throwaway.sh DATA_DIR PORT [WATCH_PID]
#
# DATA_DIR must not exist. With WATCH_PID, the cluster stops and its data
# directory is removed once that process has exited (a test binary that
# started it); without, stop it with `pg_ctl -D DATA_DIR stop`.
# As root, the server runs as the `postgres` user, which owns DATA_DIR.
# THROWAWAY_SSL_DIR=DIR turns TLS on with DIR/server.crt and DIR/server.key
# (the store's sslmode tests make them with openssl).
set -euo pipefail
data_dir="$1"
port="$2"
watch_pid="${3:-}"

bin="${PG_BIN:-}"
if [[ -z "$bin" ]]; then
    bin="$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)"
fi
if [[ -z "$bin" || ! -x "$bin/initdb" ]]; then
    echo "no PostgreSQL server binaries (apt-get install postgresql)" >&2
    exit 3
fi

as_owner=()
if [[ "$(id -u)" == 0 ]]; then
    as_owner=(runuser -u postgres --)
fi
mkdir -p "$data_dir"
password="$(head -c 18 /dev/urandom | base64 | tr -dc 'A-Za-z0-9')"
pwfile="$data_dir.pw"
printf '%s\n' "$password" >"$pwfile"
if [[ "$(id -u)" == 0 ]]; then
    chown postgres "$data_dir" "$pwfile"
fi
chmod 700 "$data_dir"
chmod 600 "$pwfile"
"${as_owner[@]}" "$bin/initdb" -D "$data_dir" -U postgres --pwfile="$pwfile" \
    --auth-local=trust --auth-host=scram-sha-256 -E UTF8 --no-sync >"$data_dir.log" 2>&1
rm -f "$pwfile"
# The settings go into the cluster's own postgresql.conf, so a restart
# (scripts/pg/ctl.sh) keeps them. Durability is not what the tests measure;
# fsync off keeps them quick. THROWAWAY_DURABLE=1 keeps it on (a benchmark
# against SQLite's synchronous=FULL).
{
    echo "port = $port"
    echo "listen_addresses = '127.0.0.1'"
    echo "unix_socket_directories = '$data_dir'"
    echo "max_connections = 200"
    if [[ -n "${THROWAWAY_SSL_DIR:-}" ]]; then
        echo "ssl = on"
        echo "ssl_cert_file = 'server.crt'"
        echo "ssl_key_file = 'server.key'"
    fi
    if [[ "${THROWAWAY_DURABLE:-}" != 1 ]]; then
        echo "fsync = off"
        echo "synchronous_commit = off"
        echo "full_page_writes = off"
    fi
} >>"$data_dir/postgresql.conf"
if [[ -n "${THROWAWAY_SSL_DIR:-}" ]]; then
    cp "$THROWAWAY_SSL_DIR/server.crt" "$THROWAWAY_SSL_DIR/server.key" "$data_dir/"
    chmod 600 "$data_dir/server.key"
    if [[ "$(id -u)" == 0 ]]; then
        chown postgres "$data_dir/server.crt" "$data_dir/server.key"
    fi
fi
"${as_owner[@]}" "$bin/pg_ctl" -D "$data_dir" -l "$data_dir/server.log" -w -t 60 start >>"$data_dir.log" 2>&1

if [[ -n "$watch_pid" ]]; then
    # setsid: the watcher outlives the test binary's process group.
    setsid bash -c '
        while kill -0 "$1" 2>/dev/null; do sleep 1; done
        '"${as_owner[*]}"' "$2/pg_ctl" -D "$3" -m immediate stop >/dev/null 2>&1
        rm -rf "$3" "$3.log"
    ' watcher "$watch_pid" "$bin" "$data_dir" </dev/null >/dev/null 2>&1 &
fi
echo "postgres://postgres:$password@127.0.0.1:$port/postgres"

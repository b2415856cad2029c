#!/usr/bin/env bash
# Stops or starts a cluster made by throwaway.sh, as its owner:
#   scripts/pg/ctl.sh stop|start DATA_DIR
# (`stop` is fast: sessions are ended, as in a server restart mid-run.)
set -euo pipefail
action="$1"
data_dir="$2"
bin="${PG_BIN:-$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)}"
as_owner=()
if [[ "$(id -u)" == 0 ]]; then
    as_owner=(runuser -u postgres --)
fi
case "$action" in
    stop) "${as_owner[@]}" "$bin/pg_ctl" -D "$data_dir" -m fast -w stop >/dev/null ;;
    start) "${as_owner[@]}" "$bin/pg_ctl" -D "$data_dir" -l "$data_dir/server.log" -w start >/dev/null ;;
    *) echo "usage: $0 stop|start DATA_DIR" >&2; exit 2 ;;
esac

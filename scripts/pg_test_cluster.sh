#!/usr/bin/env bash
# A throwaway PostgreSQL cluster for the tests that need a server (ctest label `pg`):
#   scripts/pg_test_cluster.sh start STATE_FILE   initdb in a new temporary directory, start the
#                                                 server there, write its connection URI to
#                                                 STATE_FILE (and print it)
#   scripts/pg_test_cluster.sh stop STATE_FILE    stop that server, remove its directory
#   scripts/pg_test_cluster.sh pause STATE_FILE   stop the server, keeping its data (a test of a
#                                                 server that goes away mid-session)
#   scripts/pg_test_cluster.sh resume STATE_FILE  start it again on the same data and socket
# The server listens on a Unix socket in its own directory only (listen_addresses = ''), so it
# never meets another server's port, and accepts the cluster's owner without a password (trust,
# local socket only), as every login except the members of the role dtg_password_login: those
# give their password (scram-sha-256), so that a test of a wrong password has one to get wrong
# (`CREATE ROLE u LOGIN PASSWORD 'p' IN ROLE dtg_password_login`). PostgreSQL refuses to run as
# root: as root (CI) the cluster belongs to `nobody` (runuser); otherwise to the calling user. The database superuser is named `dtg`.
# Tests read the URI from $DTG_TEST_PG_URI, or from the file $DTG_TEST_PG_URI_FILE names.
# fsync is off: the cluster's data never outlive the test run.
set -euo pipefail
action=${1:-}
state=${2:-}
[ -n "$action" ] && [ -n "$state" ] || { echo "usage: $0 start|stop|pause|resume STATE_FILE" >&2; exit 2; }

bindir=""
for d in /usr/lib/postgresql/*/bin; do [ -x "$d/initdb" ] && bindir=$d; done
as_owner() {
  if [ "$(id -u)" -eq 0 ]; then runuser -u nobody -- "$@"; else "$@"; fi
}
start_server() {  # DIR: the cluster's directory (data/, the socket, server.log)
  as_owner "$bindir/pg_ctl" -D "$1/data" -l "$1/server.log" -w -t 30 \
    -o "-c listen_addresses='' -c unix_socket_directories='$1' -c fsync=off \
        -c synchronous_commit=off -c full_page_writes=off -c max_connections=100" \
    start >/dev/null || { cat "$1/server.log" >&2; exit 1; }
}

case "$action" in
  start)
    if [ -z "$bindir" ]; then
      echo "pg_test_cluster: no PostgreSQL server installed (Debian: apt-get install postgresql)" >&2
      rm -f "$state"
      exit 0  # the pg tests then skip, saying why
    fi
    [ -f "$state" ] && "$0" stop "$state" || true
    dir=$(mktemp -d /tmp/dtg-pg.XXXXXX)
    chmod 755 "$dir"
    [ "$(id -u)" -eq 0 ] && chown nobody "$dir"
    as_owner "$bindir/initdb" -D "$dir/data" -U dtg --auth=trust --encoding=UTF8 --no-sync \
      >"$dir/initdb.log" 2>&1 || { cat "$dir/initdb.log" >&2; exit 1; }
    as_owner sed -i '1i local all +dtg_password_login scram-sha-256' "$dir/data/pg_hba.conf"
    start_server "$dir"
    as_owner "$bindir/psql" -q -h "$dir" -U dtg -d postgres \
      -c "CREATE ROLE dtg_password_login NOLOGIN" >/dev/null
    uri="postgresql://dtg@/postgres?host=$dir"
    printf '%s\n%s\n' "$uri" "$dir" >"$state"
    echo "$uri"
    ;;
  stop)
    [ -f "$state" ] || exit 0
    dir=$(sed -n 2p "$state")
    if [ -n "$dir" ] && [ -d "$dir/data" ] && [ -n "$bindir" ]; then
      as_owner "$bindir/pg_ctl" -D "$dir/data" -m immediate -w stop >/dev/null 2>&1 || true
    fi
    case "$dir" in /tmp/dtg-pg.*) rm -rf "$dir" ;; esac
    rm -f "$state"
    ;;
  pause)
    dir=$(sed -n 2p "$state")
    as_owner "$bindir/pg_ctl" -D "$dir/data" -m fast -w stop >/dev/null
    ;;
  resume)
    start_server "$(sed -n 2p "$state")"
    ;;
  *)
    echo "usage: $0 start|stop|pause|resume STATE_FILE" >&2
    exit 2
    ;;
esac

#!/usr/bin/env bash
# A throwaway OpenCue farm on this machine: PostgreSQL with Cuebot's schema, Cuebot, one RQD.
# It is what the `farm` tests run jobs on (tests/py/farm_opencue.py), and a way to try
# `python -m ocio_tonemap.farm opencue ...` before a real farm.
#
#   scripts/opencue_farm.sh build          Cuebot jar (Maven) + the farm's Python venv (RQD, cueadmin)
#   scripts/opencue_farm.sh start STATE    start the farm; its state, logs and PIDs go in STATE
#   scripts/opencue_farm.sh stop STATE     stop every process `start` started, by its PID
#   scripts/opencue_farm.sh env            print the cache folder's paths (shell assignments)
#
# Inputs (the OpenCue sources: Apache-2.0, not in Debian):
#   OTM_OPENCUE_DIR   folder with cuebot-src-min.tgz (cuebot/src/main + proto/src) and pom.xml
#                     (Cuebot's build.gradle as Maven); default ../shared/opencue beside the repo
#   OTM_OPENCUE_CACHE where the jar, the Maven repository and the venv are kept between runs;
#                     default ${XDG_CACHE_HOME:-~/.cache}/ocio-tonemap/opencue. A jar is rebuilt
#                     only when the sources or the pom change (their hash names it).
# Needs Java 17, Maven, PostgreSQL 15 (Debian: default-jdk-headless maven postgresql), and,
# run as root, the `postgres` user: PostgreSQL refuses to run as root.
# Exit 77 (a ctest skip) where a tool or the sources are missing, with the reason.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
src_dir=${OTM_OPENCUE_DIR:-$root/../shared/opencue}
cache=${OTM_OPENCUE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/ocio-tonemap/opencue}
# Cuebot's gRPC ports (its defaults): clients and RQD reports on 8443, Cuebot calls RQD on 8444
pg_port=${OTM_OPENCUE_PG_PORT:-55432}
opencue_py=1.37.0   # opencue-* on PyPI; they work with the Cuebot of the tarball (STEPS.md)

skip() { echo "SKIP: $*"; exit 77; }
die() { echo "opencue_farm.sh: $*" >&2; exit 1; }

pg_bin() {
  local d
  for d in /usr/lib/postgresql/*/bin; do [[ -x $d/pg_ctl ]] && { echo "$d"; return; }; done
  command -v pg_ctl >/dev/null && dirname "$(command -v pg_ctl)" && return
  return 1
}

need_tools() {
  [[ -f $src_dir/cuebot-src-min.tgz && -f $src_dir/pom.xml ]] ||
    skip "no OpenCue sources at $src_dir (cuebot-src-min.tgz, pom.xml; set OTM_OPENCUE_DIR)"
  command -v java >/dev/null || skip "no java (Debian: default-jdk-headless)"
  command -v mvn >/dev/null || skip "no mvn (Debian: maven)"
  pg_bin >/dev/null || skip "no PostgreSQL server (Debian: postgresql)"
  command -v psql >/dev/null || skip "no psql (Debian: postgresql-client)"
}

key() { cat "$src_dir/cuebot-src-min.tgz" "$src_dir/pom.xml" | sha256sum | cut -c1-12; }

print_env() {
  local k; k=$(key)
  printf 'OPENCUE_JAR=%q\nOPENCUE_SRC=%q\nOPENCUE_VENV=%q\n' \
    "$cache/cuebot-$k.jar" "$cache/src-$k" "$cache/venv-$opencue_py"
}

cmd_build() {
  need_tools
  local k jar srcx venv t0
  k=$(key); jar=$cache/cuebot-$k.jar; srcx=$cache/src-$k; venv=$cache/venv-$opencue_py
  mkdir -p "$cache"
  if [[ ! -x $venv/bin/rqd ]]; then
    t0=$SECONDS
    echo "== farm venv: opencue-rqd, -cueadmin, -pycue, -pyoutline $opencue_py -> $venv"
    rm -rf "$venv"
    python3 -m venv "$venv"
    # pyoutline imports `packaging` without declaring it
    "$venv/bin/pip" install -q --disable-pip-version-check opencue-proto==$opencue_py \
      opencue-pycue==$opencue_py opencue-pyoutline==$opencue_py opencue-rqd==$opencue_py \
      opencue-cueadmin==$opencue_py packaging
    echo "   $((SECONDS - t0)) s"
  fi
  if [[ ! -f $jar ]]; then
    t0=$SECONDS
    echo "== Cuebot jar with Maven (about 5 min with an empty Maven repository) -> $jar"
    rm -rf "$srcx"
    mkdir -p "$srcx/src" "$srcx/mvnbuild"
    tar -xzf "$src_dir/cuebot-src-min.tgz" -C "$srcx/src"
    cp "$src_dir/pom.xml" "$srcx/mvnbuild/pom.xml"
    (cd "$srcx/mvnbuild" && mvn -B -ntp -q -Dmaven.repo.local="$cache/m2" \
       -Dmaven.test.skip=true package) > "$cache/mvn.log" 2>&1 ||
      { tail -30 "$cache/mvn.log"; die "the Cuebot build failed (log: $cache/mvn.log)"; }
    mv "$srcx/mvnbuild/target/cuebot.jar" "$jar.tmp" && mv "$jar.tmp" "$jar"
    rm -rf "$srcx/mvnbuild/target"
    echo "   $((SECONDS - t0)) s"
  fi
}

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

cmd_start() {
  local state=${1:?usage: opencue_farm.sh start STATE}
  need_tools
  eval "$(print_env)"
  [[ -f $OPENCUE_JAR && -x $OPENCUE_VENV/bin/rqd && -d $OPENCUE_SRC/src/cuebot ]] ||
    die "not built: run scripts/opencue_farm.sh build"
  local p; for p in "$pg_port" 8443 8444 18080; do
    port_free "$p" || die "port $p is in use (another farm? scripts/opencue_farm.sh stop STATE)"
  done
  local bin; bin=$(pg_bin)
  # STATE is ours alone: a folder this script made (its marker) or a new or empty one
  if [[ -e $state ]]; then
    [[ -f $state/.opencue-farm || -z $(ls -A "$state") ]] ||
      die "STATE $state exists and is not a farm's folder (no .opencue-farm): give a new folder"
    cmd_stop "$state" > /dev/null
    rm -rf "$state"
  fi
  mkdir -p "$state"/{logs,rqdlogs,tmp}
  touch "$state/.opencue-farm"
  state=$(cd "$state" && pwd)
  local t0=$SECONDS
  # 1. PostgreSQL, in a folder of its own under /tmp (as root, PostgreSQL must run as the
  #    `postgres` user, who may not reach STATE); its path is kept in STATE/pg.dir
  local pg asuser=()
  pg=$(mktemp -d "${TMPDIR:-/tmp}/otm-opencue-pg.XXXXXX")
  echo "$pg" > "$state/pg.dir"
  if [[ $(id -u) -eq 0 ]]; then
    id postgres >/dev/null 2>&1 || die "PostgreSQL refuses root and there is no 'postgres' user"
    chown postgres: "$pg"
    asuser=(su postgres -s /bin/bash -c)
  else
    asuser=(bash -c)
  fi
  "${asuser[@]}" "'$bin/initdb' -D '$pg/data' -U postgres --auth=trust -E UTF8 > '$pg/initdb.log' 2>&1 &&
    '$bin/pg_ctl' -D '$pg/data' -l '$pg/pg.log' -w start \
      -o '-p $pg_port -k $pg -c listen_addresses=127.0.0.1 -c fsync=off' > /dev/null" ||
    die "PostgreSQL did not start (logs: $pg/)"
  export PGPASSWORD=cuebot_password
  psql -q -h 127.0.0.1 -p "$pg_port" -U postgres \
    -c "create user cuebot superuser password 'cuebot_password'" -c "create database cuebot owner cuebot"
  # 2. Cuebot's schema: its Flyway migrations in version order, then its seed data (whose last
  #    task_lock rows repeat migrations V35/V38/V46: those duplicate-key errors are expected)
  local m=$OPENCUE_SRC/src/cuebot/src/main/resources/conf/ddl/postgres f
  for f in $(ls "$m/migrations" | sort -V); do
    psql -q -v ON_ERROR_STOP=1 -h 127.0.0.1 -p "$pg_port" -U cuebot -d cuebot -f "$m/migrations/$f" \
      >> "$state/logs/schema.log" 2>&1 || die "migration $f failed (log: $state/logs/schema.log)"
  done
  psql -q -h 127.0.0.1 -p "$pg_port" -U cuebot -d cuebot -f "$m/seed_data.sql" > "$state/logs/seed.log" 2>&1 || true
  # 3. Cuebot (logs/spcue.log under its cwd); C1-only JIT starts it in about 10 s instead of 20.
  #    Cuebot and RQD each lead a process group of their own (setsid), so that stop ends them
  #    with what they started
  (cd "$state" && CUE_FRAME_LOG_DIR=$state/rqdlogs exec setsid java \
     ${OTM_OPENCUE_JAVA_OPTS:--Xmx1g -XX:TieredStopAtLevel=1 -XX:+UseSerialGC} -jar "$OPENCUE_JAR" \
     --datasource.cue-data-source.jdbc-url=jdbc:postgresql://127.0.0.1:$pg_port/cuebot \
     --datasource.cue-data-source.username=cuebot --datasource.cue-data-source.password=cuebot_password \
     --server.port=18080 > "$state/logs/cuebot.out" 2>&1) &
  echo $! > "$state/cuebot.pid"
  until grep -q "Started CuebotApplication" "$state/logs/spcue.log" 2>/dev/null; do
    kill -0 "$(cat "$state/cuebot.pid")" 2>/dev/null ||
      { tail -20 "$state/logs/cuebot.out"; die "Cuebot exited (log: $state/logs/cuebot.out)"; }
    ((SECONDS - t0 < 300)) || die "Cuebot did not start in 300 s (log: $state/logs/spcue.log)"
    sleep 0.5
  done
  # 4. RQD. LOAD_MODIFIER cancels the machine's load average, which Cuebot otherwise subtracts
  #    from the idle cores (a busy shared machine then never gets a frame); a 5 s report
  #    interval instead of a random 5-30 s, since Cuebot books a host when it reports.
  cat > "$state/rqd.conf" <<CONF
[Override]
RQD_BECOME_JOB_USER = False
RQD_USE_PATH_ENV_VAR = 1
OVERRIDE_NIMBY = False
OVERRIDE_IS_DESKTOP = False
DEFAULT_FACILITY = local
CONSOLE_LOG_LEVEL = INFO
RQD_GRPC_PORT = 8444
CUEBOT_GRPC_PORT = 8443
LOAD_MODIFIER = -100000
CONF
  cat > "$state/rqd_fast.py" <<'PY'
import sys
import rqd.rqconstants as c
c.RQD_MAX_PING_INTERVAL_SEC = c.RQD_MIN_PING_INTERVAL_SEC
from rqd.__main__ import main
sys.exit(main())
PY
  (cd "$state" && TMPDIR=$state/tmp CUEBOT_HOSTNAME=localhost exec setsid "$OPENCUE_VENV/bin/python" \
     "$state/rqd_fast.py" -c "$state/rqd.conf" --nimbyoff > "$state/logs/rqd.out" 2>&1) &
  echo $! > "$state/rqd.pid"
  local hosts=""
  until [[ $hosts == *" UP "* ]]; do
    hosts=$(CUEBOT_HOSTS=localhost "$OPENCUE_VENV/bin/cueadmin" -lh 2>/dev/null || true)
    [[ $hosts == *" UP "* ]] && break
    kill -0 "$(cat "$state/rqd.pid")" 2>/dev/null ||
      { tail -20 "$state/logs/rqd.out"; die "RQD exited (log: $state/logs/rqd.out)"; }
    ((SECONDS - t0 < 360)) || die "RQD's host did not come up (log: $state/logs/rqd.out)"
    sleep 0.5
  done
  echo "farm up in $((SECONDS - t0)) s: CUEBOT_HOSTS=localhost, state $state"
}

# The PID in STATE/NAME.pid, if that process is still the one started (its command line names WHAT)
started_pid() {
  local f=$1/$2.pid what=$3 pid
  [[ -f $f ]] || return 1
  pid=$(cat "$f")
  [[ $pid =~ ^[0-9]+$ ]] && tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null | grep -q -- "$what" || return 1
  echo "$pid"
}

cmd_stop() {
  local state=${1:?usage: opencue_farm.sh stop STATE} name what pid i
  for name in rqd cuebot; do
    what=$([[ $name == rqd ]] && echo rqd_fast.py || echo cuebot-)
    if pid=$(started_pid "$state" "$name" "$what"); then
      # the whole process group: RQD's running frames too
      kill -TERM -- "-$pid" 2>/dev/null || kill "$pid" 2>/dev/null || true
      for i in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
      kill -KILL -- "-$pid" 2>/dev/null || true
    fi
    rm -f "$state/$name.pid"
  done
  local pg; pg=$(cat "$state/pg.dir" 2>/dev/null || true)
  if [[ -n $pg && -f $pg/data/postmaster.pid ]]; then
    local bin; bin=$(pg_bin)
    if [[ $(id -u) -eq 0 ]]; then
      su postgres -s /bin/bash -c "'$bin/pg_ctl' -D '$pg/data' -m fast stop" > /dev/null || true
    else
      "$bin/pg_ctl" -D "$pg/data" -m fast stop > /dev/null || true
    fi
  fi
  [[ -n $pg && -d $pg ]] && rm -rf "$pg"
  rm -f "$state/pg.dir"
  echo "farm stopped"
}

case ${1:-} in
  build) cmd_build ;;
  start) shift; cmd_start "$@" ;;
  stop) shift; cmd_stop "$@" ;;
  env) need_tools; print_env ;;
  *) sed -n '2,20p' "$0"; exit 2 ;;
esac

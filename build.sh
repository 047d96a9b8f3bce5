#!/usr/bin/env bash
# The one build entry point of tlp-surge (page, dist, tests, bench).
#
#   ./build.sh          build the wasm, the JS glue and the vendored uPlot into www/
#   ./build.sh serve    build, then serve www/ on http://127.0.0.1:8080
#   ./build.sh dist     build, then write the self-contained dist/tlp-surge.html
#   ./build.sh test     install what is missing, run the native, wasm and browser tests
#   ./build.sh bench    build, run www/bench.html in headless Chromium, then cargo bench
#   ./build.sh screenshots  build, then update the screenshots in docs/ (the tests
#                       write theirs to test-output/ only)
#
# Idempotent; works as root on a fresh Debian machine with cargo, node and npm.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$ROOT"

export PATH="$HOME/.cargo/bin:$PATH"
PORT="${PORT:-8080}"
WASM_TARGET=wasm32-unknown-unknown
CRATE=tlp_surge
CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"

log() { printf '\033[1m[build.sh]\033[0m %s\n' "$*" >&2; }

# ---------------------------------------------------------------- installs
wasm_bindgen_version() {
    # The exact version pinned in Cargo.lock.
    awk '/^name = "wasm-bindgen"$/ { getline; gsub(/"/, "", $3); print $3; exit }' Cargo.lock
}

ensure_wasm_target() {
    if ! rustup target list --installed 2>/dev/null | grep -qx "$WASM_TARGET"; then
        log "rustup target add $WASM_TARGET"
        rustup target add "$WASM_TARGET"
    fi
}

ensure_wasm_bindgen() {
    local want have
    want="$(wasm_bindgen_version)"
    have="$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)"
    if [ "$have" != "$want" ]; then
        log "cargo install wasm-bindgen-cli --version $want (have: ${have:-none})"
        cargo install wasm-bindgen-cli --version "$want" --force
    fi
}

ensure_chromium() {
    if [ ! -x "$CHROMIUM" ]; then
        log "installing Debian chromium"
        apt-get update
        DEBIAN_FRONTEND=noninteractive apt-get install -y chromium
    fi
}

ensure_node_modules() {
    # npm ci when node_modules is missing or older than package-lock.json.
    local stamp=node_modules/.package-lock.json
    if [ ! -f "$stamp" ] || [ package-lock.json -nt "$stamp" ] \
        || [ ! -x node_modules/.bin/wasm-opt ] || [ ! -f node_modules/uplot/dist/uPlot.esm.js ] \
        || [ ! -d node_modules/playwright-core ]; then
        log "npm ci"
        npm ci --no-audit --no-fund
    fi
}

ensure_build_tools() {
    ensure_wasm_target
    ensure_wasm_bindgen
    ensure_node_modules
}

# ---------------------------------------------------------------- build
build_page() {
    ensure_build_tools
    log "cargo build --lib --release --target $WASM_TARGET"
    cargo build --lib --release --target "$WASM_TARGET"
    local raw="${CARGO_TARGET_DIR:-target}/$WASM_TARGET/release/$CRATE.wasm"
    mkdir -p www/pkg www/vendor
    log "wasm-bindgen --target web"
    wasm-bindgen --target web --out-dir www/pkg "$raw"
    local bg="www/pkg/${CRATE}_bg.wasm"
    # wasm-opt from the npm package binaryen (Debian's binaryen 108 writes
    # modules Chromium rejects). The features are the ones rustc's
    # wasm32-unknown-unknown target enables by default.
    log "wasm-opt -Oz ($(stat -c %s "$bg") bytes before)"
    node_modules/.bin/wasm-opt -Oz \
        --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
        --enable-mutable-globals --enable-reference-types --enable-multivalue --enable-simd \
        "$bg" -o "$bg.opt"
    mv "$bg.opt" "$bg"
    log "wasm: $(stat -c %s "$bg") bytes"
    cp node_modules/uplot/dist/uPlot.esm.js node_modules/uplot/dist/uPlot.min.css www/vendor/
    # The service worker's file list and cache version: a hash of the built files.
    node www/tools/build-version.mjs www >&2
}

# Writes dist/tlp-surge.html: every module of the page wrapped in a function
# scope and concatenated into one inline <script type="module">, the worker
# as a Blob-URL module worker, the wasm base64-inlined, the CSS inlined.
build_dist() {
    mkdir -p dist
    node www/tools/inline.mjs www dist/tlp-surge.html
    log "dist/tlp-surge.html: $(stat -c %s dist/tlp-surge.html) bytes"
}

# ---------------------------------------------------------------- serve
SERVER_PID=""
start_server() {
    log "serving www/ on http://127.0.0.1:$PORT/"
    python3 -m http.server "$PORT" --bind 127.0.0.1 --directory www >/dev/null 2>&1 &
    SERVER_PID=$!
    for _ in $(seq 50); do
        if python3 - "$PORT" <<'EOF' 2>/dev/null; then return 0; fi
import socket, sys
socket.create_connection(("127.0.0.1", int(sys.argv[1])), timeout=0.2).close()
EOF
        sleep 0.1
    done
    log "server did not start"; return 1
}
stop_server() {
    if [ -n "$SERVER_PID" ]; then kill "$SERVER_PID" 2>/dev/null || true; wait "$SERVER_PID" 2>/dev/null || true; SERVER_PID=""; fi
}

# ---------------------------------------------------------------- commands
cmd_build() { build_page; }

cmd_serve() {
    build_page
    echo "Open http://127.0.0.1:$PORT/ (Ctrl-C to stop)"
    exec python3 -m http.server "$PORT" --bind 127.0.0.1 --directory www
}

cmd_dist() { build_page; build_dist; }

FAILED_STAGES=()
# Sets CPU_NOW to the CPU seconds (user + sys) of this shell's finished child
# processes (`times` runs in this shell: a command substitution would report
# its own subshell's children).
CPU_NOW=0
children_cpu() {
    local out
    out="$(mktemp)"
    times >"$out"
    CPU_NOW=$(awk 'NR == 2 { t = 0; for (i = 1; i <= 2; i++) { split($i, p, "m"); sub("s", "", p[2]); t += 60 * p[1] + p[2] } printf "%.1f", t }' "$out")
    rm -f "$out"
}

# Runs one test stage; a failure is recorded and the next stages still run,
# so one run reports every failing suite. cmd_test exits non-zero at the end.
# Each stage's wall clock and CPU time are logged and listed at the end.
STAGE_TIMES=()
stage() {
    local name="$1"; shift
    log "stage: $name"
    local t0 c0 rc=0
    t0=$(date +%s)
    children_cpu
    c0=$CPU_NOW
    "$@" || rc=$?
    local took cpu
    took=$(( $(date +%s) - t0 ))
    children_cpu
    cpu=$(awk -v a="$CPU_NOW" -v b="$c0" 'BEGIN { printf "%.0f", a - b }')
    STAGE_TIMES+=("${took} s wall, ${cpu} s CPU: $name")
    if [ "$rc" -eq 0 ]; then
        log "stage passed (${took} s wall, ${cpu} s CPU user+sys): $name"
    else
        log "STAGE FAILED (${took} s wall, ${cpu} s CPU user+sys): $name"
        FAILED_STAGES+=("$name")
    fi
}

# Runs a stage in the background: its output goes to a log printed when it
# is joined ([`join_stages`]), its wall and CPU times (the subshell's own
# children) and its failure are handed back through a file. The stages of
# one background job run one after another.
BG_PIDS=()
BG_FILES=()
background() {
    local log result
    log="$(mktemp)"
    result="$(mktemp)"
    (
        STAGE_TIMES=()
        FAILED_STAGES=()
        while [ "$#" -gt 0 ]; do
            local name="$1" cmd="$2"
            shift 2
            stage "$name" "$cmd"
        done
        { printf 'T\t%s\n' "${STAGE_TIMES[@]}"; if [ "${#FAILED_STAGES[@]}" -ne 0 ]; then printf 'F\t%s\n' "${FAILED_STAGES[@]}"; fi; } >"$result"
    ) >"$log" 2>&1 &
    BG_PIDS+=("$!")
    BG_FILES+=("$log $result")
    while [ "$#" -gt 0 ]; do
        log "started in the background (output shown when it ends): $1"
        shift 2
    done
}

# Waits for background job `i` (0-based, in the order started): its log,
# then its stage times and failures added to this shell's.
join_stages() {
    local i="$1" log result kind line
    wait "${BG_PIDS[$i]}" || true
    read -r log result <<<"${BG_FILES[$i]}"
    cat "$log" >&2
    while IFS=$'\t' read -r kind line; do
        case "$kind" in
            T) STAGE_TIMES+=("$line") ;;
            F) FAILED_STAGES+=("$line") ;;
        esac
    done <"$result"
    rm -f "$log" "$result"
}

stage_failed() {
    local s
    for s in "${FAILED_STAGES[@]}"; do [ "$s" = "$1" ] && return 0; done
    return 1
}

# The native tests in the `ci` profile (release optimisation without full
# LTO: the ~20 test binaries link in seconds; the results are bit-identical
# to --release), the ignored ones (the 10^4-case scale test, Galerkin
# against extrapolated plain matching) included. cargo-nextest runs the
# tests of all binaries in parallel, one process per test, the slowest first
# (.config/nextest.toml); without it, cargo test runs the binaries one after
# another.
# Niced a little: the page build and the browser tests, which run beside,
# get a core first when both want one.
native_tests() {
    if command -v cargo-nextest >/dev/null 2>&1; then
        nice -n 5 cargo nextest run --cargo-profile ci --no-fail-fast --run-ignored all
    else
        nice -n 5 cargo test --profile ci --no-fail-fast -- --include-ignored
    fi
}

wasm_tests() {
    CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
        cargo test --release --target "$WASM_TARGET" --test wasm
}

# The page the browser tests load (www/ and dist/), built as its own
# process: `set -e` is off inside a stage (an `if` condition).
page_build() {
    "$ROOT/build.sh" dist
}

# Browser test files run two at a time: each file has its own server and
# browser, and no test measures time.
BROWSER_CONCURRENCY="${BROWSER_CONCURRENCY:-2}"
browser_tests() {
    # A failed page build must not test stale output.
    if stage_failed "$PAGE_STAGE"; then
        log "the page build failed: no browser tests"; return 1
    fi
    # The CLI of the native stage (ci profile, bit-identical to --release):
    # no second, fully link-time-optimised build (waits for the native
    # stage's build, then finds it fresh).
    log "cargo build --profile ci --bin tlp (reference numbers for the browser tests)"
    cargo build --profile ci --bin tlp || return 1
    mkdir -p test-output
    TLP_BIN="${CARGO_TARGET_DIR:-$ROOT/target}/ci/tlp" CHROMIUM="$CHROMIUM" \
        node --test --test-concurrency="$BROWSER_CONCURRENCY" tests/browser/
}

ensure_clippy() {
    if ! cargo clippy --version >/dev/null 2>&1; then
        log "rustup component add clippy"
        rustup component add clippy
    fi
}

clippy_checks() {
    cargo clippy --all-targets -- -D warnings \
        && cargo clippy --lib --target "$WASM_TARGET" -- -D warnings
}

PAGE_STAGE="page build (./build.sh dist)"
# The stages overlap on the 2 cores: the native tests (niced) and clippy
# start at once in the background beside the page build (each cargo build
# holds its own profile's lock; the wasm tests would hold the page build's
# while they run, so they start after it), then the browser tests; the
# background stages' output is printed when they are joined.
cmd_test() {
    ensure_build_tools
    ensure_chromium
    ensure_clippy
    local t0
    t0=$(date +%s)
    background "native tests (ci profile, the ignored ones included; niced)" native_tests
    background "clippy (native all targets, wasm lib; -D warnings)" clippy_checks
    stage "$PAGE_STAGE" page_build
    background "wasm tests (wasm-bindgen-test-runner, node)" wasm_tests
    stage "browser tests (node --test tests/browser/, $BROWSER_CONCURRENCY files at a time)" browser_tests
    join_stages 1
    join_stages 2
    join_stages 0
    log "stage times (the stages overlap: the wall times add up to more than the run):"
    for line in "${STAGE_TIMES[@]}"; do
        log "  $line"
    done
    log "  $(( $(date +%s) - t0 )) s wall in all"
    if [ "${#FAILED_STAGES[@]}" -ne 0 ]; then
        log "FAILED: ${FAILED_STAGES[*]}"
        exit 1
    fi
    log "all test stages passed"
}

cmd_bench() {
    build_page
    ensure_chromium
    trap stop_server EXIT
    start_server
    log "browser bench: www/bench.html in headless Chromium"
    local json
    json="$(BENCH_URL="http://127.0.0.1:$PORT/bench.html" CHROMIUM="$CHROMIUM" node tests/browser/run-bench.mjs)"
    stop_server
    mkdir -p test-output
    printf '%s\n' "$json" > test-output/bench-browser.json
    log "cargo bench"
    cargo bench 2>&1 | tee test-output/bench-native.txt
    # native_ratio = browser geometry_ms_median / native median of the same
    # work (criterion's curve_200_periods/full_recompute_N15), null without it.
    # ratios: the targets of the converged default against the paper's plain
    # N = 15 truncation, every figure from this one run (null when missing).
    local crit="${CARGO_TARGET_DIR:-target}/criterion/curve_200_periods"
    json="$(CRIT="$crit" node -e '
        const fs = require("fs");
        const j = JSON.parse(fs.readFileSync(0, "utf8"));
        const median = (name) => {
          try { return JSON.parse(fs.readFileSync(`${process.env.CRIT}/${name}/new/estimates.json`, "utf8")).median.point_estimate / 1e6; }
          catch { return null; }
        };
        const n15 = median("full_recompute_N15");
        const m9 = median("galerkin_full_recompute_M9");
        j.native_ms_median = n15 === null ? null : Math.round(n15 * 1e3) / 1e3;
        j.native_ratio = n15 === null ? null : Math.round(j.geometry_ms_median / n15 * 100) / 100;
        j.native_galerkin_ms_median = m9 === null ? null : Math.round(m9 * 1e3) / 1e3;
        const ratio = (num, den, target) => {
          const value = (typeof num === "number" && typeof den === "number" && den > 0) ? Math.round(num / den * 1000) / 1000 : null;
          return { value, target, met: value === null || target === null ? null : value <= target };
        };
        j.ratios = {
          "pool_galerkin_geometry/pool_geometry": ratio(j.pool_galerkin_geometry_ms_median, j.pool_geometry_ms_median, 2),
          "pool_galerkin_dynamics/pool_geometry": ratio(j.pool_galerkin_dynamics_ms_median, j.pool_geometry_ms_median, 0.5),
          "native galerkin_full_recompute_M9/full_recompute_N15": ratio(m9, n15, 2),
          // The worker pool against one thread, the same geometry changes.
          "pool_geometry/geometry": ratio(j.pool_geometry_ms_median, j.geometry_ms_median, 0.65),
          "pool_galerkin_geometry/galerkin_geometry": ratio(j.pool_galerkin_geometry_ms_median, j.galerkin_geometry_ms_median, 0.65),
          // The full page (every view open): mass slider to the redrawn curve.
          "page_dynamics/pool_galerkin_dynamics": ratio(j.page_dynamics_ms_median, j.pool_galerkin_dynamics_ms_median, 2),
          // Sea state: an Hs/Tp move (fluid table cached), and the first
          // sea statistics after a geometry change (the table built).
          "sea/pool_geometry": ratio(j.sea_ms_median, j.pool_geometry_ms_median, 4),
          "sea_first/pool_galerkin_geometry": ratio(j.sea_first_ms_median, j.pool_galerkin_geometry_ms_median, 10),
          // The nonlinear-drag view: its 60-period harmonic-balance curve.
          "nonlinear/pool_geometry": ratio(j.nonlinear_ms_median, j.pool_geometry_ms_median, 10),
        };
        console.log(JSON.stringify(j, null, 2));
    ' <<<"$json")"
    printf '%s\n' "$json" > test-output/bench.json
    echo "browser bench (test-output/bench.json; native_ratio and ratios from cargo bench curve_200_periods):"
    printf '%s\n' "$json"
}

# The docs/ images, on purpose (tests/browser/screenshots.mjs).
cmd_screenshots() {
    build_page
    ensure_chromium
    CHROMIUM="$CHROMIUM" node tests/browser/screenshots.mjs
}

case "${1:-build}" in
    build|"") cmd_build ;;
    serve) cmd_serve ;;
    dist) cmd_dist ;;
    test) cmd_test ;;
    bench) cmd_bench ;;
    screenshots) cmd_screenshots ;;
    *) echo "usage: $0 [build|serve|dist|test|bench|screenshots]" >&2; exit 2 ;;
esac

#!/usr/bin/env bash
# Build, serve and test Floquet Lab: the native crate, its WebAssembly build and the page.
#
#   ./build.sh wasm          build wasm32-unknown-unknown (release), wasm-bindgen into www/pkg,
#                            wasm-opt -O3 when binaryen >= 110 is installed
#   ./build.sh serve [PORT]  build the wasm, then serve www/ on http://127.0.0.1:PORT/ (8000)
#   ./build.sh test          native `cargo test --release`, the CLI, the wasm build, then the
#                            browser tests in tests/e2e (headless Debian Chromium); installs
#                            what is missing (Debian chromium, nodejs, npm, python3; the
#                            wasm-bindgen CLI; npm packages) first
#   ./build.sh tools         only install/check the wasm-bindgen CLI of the pinned version
#   ./build.sh vendor        npm ci in tools/vendor and copy the page's libraries (uPlot) with
#                            their licences into www/vendor/ (committed: the page needs no npm)
#   ./build.sh offline [DIR] only list what the service worker keeps for offline use, with its
#                            version, in DIR/pkg/offline.js (DIR www; wasm, serve, test do it)
#   ./build.sh bench         benchmarks: `floquet-lab bench` natively, then the same code as
#                            wasm in headless Chromium (tests/e2e/bench.mjs, www/bench.html on
#                            its own module www/bench-pkg); writes BENCHMARKS.md from a tree
#                            without changes only (FLOQUET_BENCH_DIRTY=1: target/bench/ instead)
#
# Toolchain routes for wasm (FLOQUET_WASM_ROUTE=auto|rustup|offline, default auto):
#   rustup   rustup's cargo, when `rustup target list --installed` has wasm32-unknown-unknown
#            or `rustup target add wasm32-unknown-unknown` succeeds (the usual route).
#   offline  Debian's rustc-web/cargo-web 1.96 (/usr/bin/cargo) building std from
#            rust-web-src with RUSTC_BOOTSTRAP=1 -Zbuild-std=std,panic_abort, linked by wasm-ld.
# Each route has its own target directory under target-wasm/, apart from the native target/.
# The module is built with wasm SIMD (-C target-feature=+simd128; every current browser has
# it); FLOQUET_WASM_SIMD=0 builds without (target directory suffix -nosimd).
# A module is rebuilt only when its sources, manifests, the functions here that build it or
# its settings changed (the digest in www/pkg/.stamp); FLOQUET_WASM_FORCE=1 rebuilds it anyway.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cd "$ROOT"
# `cargo install` puts wasm-bindgen here; rustup puts its proxies here.
CARGO_BIN_DIR=${CARGO_HOME:-$HOME/.cargo}/bin
if [ -d "$CARGO_BIN_DIR" ]; then PATH=$CARGO_BIN_DIR:$PATH; fi

WASM_TARGET=wasm32-unknown-unknown
CRATE_LIB=floquet_lab
PKG_DIR=www/pkg
# The bench page's module: the page's code and the benchmarks (cargo feature bench).
BENCH_PKG_DIR=www/bench-pkg
ROUTE=${FLOQUET_WASM_ROUTE:-auto}
SIMD=${FLOQUET_WASM_SIMD:-1}
if [ "$SIMD" = 1 ]; then
    WASM_RUSTFLAGS="-C target-feature=+simd128"
    WASM_OPT_SIMD=--enable-simd
    WASM_DIR_SUFFIX=
else
    WASM_RUSTFLAGS=
    WASM_OPT_SIMD=
    WASM_DIR_SUFFIX=-nosimd
fi
DEBIAN_WASM_PACKAGES=(rustc-web cargo-web rust-web-src lld)

say() { printf '==> %s\n' "$*" >&2; }
die() { printf 'build.sh: error: %s\n' "$*" >&2; exit 1; }

usage() {
    sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit "${1:-2}"
}

# Run a command as root: directly when we are root, through sudo when it asks no password.
as_root() {
    if [ "$(id -u)" = 0 ]; then
        "$@"
    elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
        sudo "$@"
    else
        return 1
    fi
}

can_be_root() {
    [ "$(id -u)" = 0 ] || { command -v sudo >/dev/null && sudo -n true 2>/dev/null; }
}

apt_install() {
    if ! can_be_root; then
        die "missing Debian packages: $* (not root and no password-less sudo: install them with 'apt-get install $*')"
    fi
    say "installing Debian packages: $*"
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "$@" >&2 \
        || { as_root apt-get update >&2 && as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "$@" >&2; } \
        || die "apt-get install $* failed"
}

# The wasm-bindgen version pinned in Cargo.lock; Cargo.toml must pin the same with "=".
pinned_bindgen_version() {
    local lock toml
    lock=$(awk '$0 == "name = \"wasm-bindgen\"" { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
    [ -n "$lock" ] || die "Cargo.lock has no wasm-bindgen entry (run a wasm build once to lock it)"
    toml=$(sed -n 's/^wasm-bindgen *= *"=\([0-9.]*\)".*/\1/p' Cargo.toml)
    [ -n "$toml" ] || die "Cargo.toml must pin wasm-bindgen exactly (wasm-bindgen = \"=$lock\")"
    [ "$lock" = "$toml" ] || die "wasm-bindgen is $toml in Cargo.toml but $lock in Cargo.lock"
    printf '%s\n' "$lock"
}

# rustup's proxies (cargo, rustc) sit beside rustup itself.
rustup_bin() { printf '%s/%s\n' "$(dirname "$(command -v rustup)")" "$1"; }

# Host cargo for native work and for `cargo install`: rustup's when present.
host_cargo() {
    if command -v rustup >/dev/null && [ -x "$(rustup_bin cargo)" ]; then
        rustup_bin cargo
    elif command -v cargo >/dev/null; then
        command -v cargo
    else
        die "no cargo found: install rustup (https://rustup.rs) or Debian's cargo"
    fi
}

ensure_wasm_bindgen() {
    local want have
    want=$(pinned_bindgen_version)
    have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
    if [ "$have" != "$want" ]; then
        say "wasm-bindgen CLI is '${have:-not installed}', the crate pins $want: cargo install wasm-bindgen-cli --version $want"
        # No --locked: one of the CLI's locked dependency versions is missing from the registry.
        "$(host_cargo)" install wasm-bindgen-cli --version "$want" >&2 \
            || die "cargo install wasm-bindgen-cli --version $want failed"
        hash -r
        have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
    fi
    [ "$have" = "$want" ] || die "wasm-bindgen on PATH ($(command -v wasm-bindgen || echo none)) is '${have:-none}', but the crate pins $want; put $CARGO_BIN_DIR first on PATH"
    say "wasm-bindgen CLI $have matches the crate"
}

rustup_route_available() {
    command -v rustup >/dev/null || return 1
    if rustup target list --installed 2>/dev/null | grep -qx "$WASM_TARGET"; then
        return 0
    fi
    say "rustup has no $WASM_TARGET standard library: trying 'rustup target add $WASM_TARGET'"
    timeout 180 rustup target add "$WASM_TARGET" >&2
}

ensure_offline_route() {
    local missing=()
    [ -x /usr/bin/cargo ] && [ -x /usr/bin/rustc ] || missing+=(rustc-web cargo-web)
    [ -d /usr/lib/rustlib/src/rust/library ] || missing+=(rust-web-src)
    command -v wasm-ld >/dev/null || missing+=(lld)
    if [ ${#missing[@]} -gt 0 ]; then
        apt_install "${DEBIAN_WASM_PACKAGES[@]}"
    fi
    [ -d /usr/lib/rustlib/src/rust/library ] || die "rust-web-src did not provide /usr/lib/rustlib/src/rust/library"
}

# Sets WASM_OUT to the built .wasm file. $1: "bench" for the bench page's module (the default
# features, with the benchmarks, in a target directory of its own); empty for the page's
# (--no-default-features: no benchmark code).
build_wasm_module() {
    local features=${1:-}
    local feature_args=(--no-default-features) feature_dir=
    if [ -n "$features" ]; then
        feature_args=(--features "$features")
        feature_dir=-$features
    fi
    local route=$ROUTE
    if [ "$route" = auto ]; then
        if rustup_route_available; then
            route=rustup
        else
            say "no wasm32 standard library from rustup: using the offline route"
            route=offline
        fi
    fi
    local target_dir=$ROOT/target-wasm/$route$WASM_DIR_SUFFIX$feature_dir
    case $route in
        rustup)
            command -v rustup >/dev/null || die "FLOQUET_WASM_ROUTE=rustup but rustup is not installed"
            rustup target list --installed | grep -qx "$WASM_TARGET" \
                || die "rustup has no $WASM_TARGET target (rustup target add $WASM_TARGET)"
            say "route: rustup ($("$(rustup_bin rustc)" --version))"
            say "cargo build --release --target $WASM_TARGET (target dir ${target_dir#"$ROOT"/})"
            env -u RUSTC -u RUSTC_BOOTSTRAP CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="$WASM_RUSTFLAGS" \
                "$(rustup_bin cargo)" build --release --lib "${feature_args[@]}" \
                --target "$WASM_TARGET" --target-dir "$target_dir"
            ;;
        offline)
            ensure_offline_route
            say "route: offline, Debian $(/usr/bin/rustc --version) building std from source (-Zbuild-std)"
            say "cargo build --release --target $WASM_TARGET -Zbuild-std=std,panic_abort (target dir ${target_dir#"$ROOT"/})"
            PATH=/usr/bin:$PATH RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc RUSTC_BOOTSTRAP=1 \
                CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER=wasm-ld \
                CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="$WASM_RUSTFLAGS" \
                /usr/bin/cargo build --release --lib "${feature_args[@]}" --target "$WASM_TARGET" --target-dir "$target_dir" \
                -Zbuild-std=std,panic_abort
            ;;
        *) die "FLOQUET_WASM_ROUTE must be auto, rustup or offline (got '$ROUTE')" ;;
    esac
    WASM_OUT=$target_dir/$WASM_TARGET/release/$CRATE_LIB.wasm
    [ -f "$WASM_OUT" ] || die "the build did not produce $WASM_OUT"
}

# A wasm-opt of binaryen >= 110: the one on PATH, else npm's (tools/binaryen), else none.
find_wasm_opt() {
    local v
    v=$(wasm-opt --version 2>/dev/null | sed -n 's/^wasm-opt version \([0-9]*\).*/\1/p' || true)
    if [ -n "$v" ] && [ "$v" -ge 110 ]; then
        command -v wasm-opt
        return
    fi
    local npm_opt=$ROOT/tools/binaryen/node_modules/.bin/wasm-opt
    if [ ! -x "$npm_opt" ] && command -v npm >/dev/null; then
        say "wasm-opt ${v:-not installed} is older than 110: npm ci in tools/binaryen (binaryen's own wasm-opt)" 
        (cd "$ROOT/tools/binaryen" && npm ci --no-audit --no-fund >&2) || say "npm ci in tools/binaryen failed"
    fi
    if [ -x "$npm_opt" ]; then
        printf '%s\n' "$npm_opt"
    fi
}

# Builds a module into $1 (www/…) with the cargo features $2 and optimises it.
build_pkg() {
    local pkg=$1 features=${2:-}
    ensure_wasm_bindgen
    # wasm-bindgen and wasm-opt -O3 take about a minute: a module built from the same sources
    # and settings is kept (FLOQUET_WASM_FORCE=1 rebuilds it anyway).
    local stamp
    stamp=$(source_stamp "$features")
    if [ "${FLOQUET_WASM_FORCE:-0}" != 1 ] && [ -f "$pkg/${CRATE_LIB}_bg.wasm" ] && [ "$(cat "$pkg/.stamp" 2>/dev/null)" = "$stamp" ]; then
        say "$pkg/ is up to date with src/, Cargo.toml, Cargo.lock and the build settings (stamp $stamp): kept, no cargo, wasm-bindgen or wasm-opt"
        return
    fi
    build_wasm_module "$features"
    rm -rf "$pkg"
    with_ticker "wasm-bindgen --target web --out-dir $pkg" wasm-bindgen --target web --no-typescript --out-dir "$pkg" "$WASM_OUT"
    local bg=$pkg/${CRATE_LIB}_bg.wasm
    # Binaryen <= 108 (Debian 12 ships 108) mislabels wasm-bindgen's externref table when it
    # rewrites the module, and the page then fails at load in WebAssembly.Table.set/grow;
    # fixed in binaryen 110. So only a new enough wasm-opt is used: the installed one if it
    # is >= 110, else npm's binaryen (tools/binaryen, installed offline-capable by npm ci).
    local opt
    opt=$(find_wasm_opt)
    if [ -z "$opt" ]; then
        say "no wasm-opt >= 110 (installed or from npm): keeping the module as rustc and wasm-bindgen made it"
    else
        say "wasm-opt -O3 ($opt, $("$opt" --version 2>/dev/null)): about a minute"
        with_ticker "wasm-opt -O3" "$opt" -O3 --enable-reference-types --enable-bulk-memory --enable-nontrapping-float-to-int \
            --enable-sign-ext --enable-mutable-globals --enable-multivalue $WASM_OPT_SIMD \
            "$bg" -o "$bg.opt" || die "wasm-opt failed on $bg"
        mv "$bg.opt" "$bg"
    fi
    printf '%s\n' "$stamp" >"$pkg/.stamp"
    say "wrote $pkg/ ($(du -k "$bg" | cut -f1) KiB of wasm, $(( $(gzip -9 -c "$bg" | wc -c) / 1024 )) KiB gzipped)"
}

# A digest of what a module is built from: the crate's sources and manifests, the functions
# of this script that build it and their flags (not the rest of the script: editing `serve`
# or the tests' steps keeps the module), the features, the SIMD setting and the route asked for.
source_stamp() {
    {
        find src Cargo.toml Cargo.lock -type f -print0 | sort -z | xargs -0 sha256sum
        declare -f build_pkg build_wasm_module find_wasm_opt ensure_offline_route source_stamp
        printf 'rustflags=%s opt=%s target=%s\n' "$WASM_RUSTFLAGS" "$WASM_OPT_SIMD" "$WASM_TARGET"
        printf 'features=%s simd=%s route=%s wasm-bindgen=%s rustc=%s\n' "${1:-}" "$SIMD" "$ROUTE" "$(wasm-bindgen --version 2>/dev/null)" "$(rustc --version 2>/dev/null)"
    } | sha256sum | cut -c1-16
}

# Runs a command that prints nothing for a long while (wasm-bindgen, wasm-opt), saying every
# 10 s that it still runs and for how long.
with_ticker() {
    local what=$1 start=$SECONDS pid rc=0
    shift
    "$@" &
    pid=$!
    while ! wait_for "$pid" 10; do
        say "$what: still running, $((SECONDS - start)) s"
    done
    wait "$pid" || rc=$?
    [ "$rc" = 0 ] && say "$what: done in $((SECONDS - start)) s"
    return "$rc"
}

# True once process $1 has ended, false when it still runs after $2 seconds.
wait_for() {
    local k
    for ((k = 0; k < $2 * 10; k++)); do
        kill -0 "$1" 2>/dev/null || return 0
        sleep 0.1
    done
    return 1
}

# What the service worker (www/sw.js) keeps for offline use: every file the page loads from
# www/ (not the bench page's), listed in $1/pkg/offline.js with a version that is the digest
# of their names and contents. Any change to any of them is a new version, whose cache
# replaces the old one in browsers that open the page again.
write_offline_list() {
    local dir=${1:-www} files version
    [ -f "$dir/index.html" ] || die "$dir has no index.html"
    mkdir -p "$dir/pkg"
    files=$(cd "$dir" && find . -type f ! -name '.*' ! -name 'bench*' ! -path './bench-pkg/*' ! -path './pkg/offline.js' \
        | sed 's|^\./||' | LC_ALL=C sort)
    version=$(cd "$dir" && printf '%s\n' "$files" | tr '\n' '\0' | xargs -0 sha256sum | sha256sum | cut -c1-16)
    {
        printf '// Written by build.sh (write_offline_list): the files www/sw.js keeps for offline use, and their digest.\n'
        printf 'self.OFFLINE = {\n  version: %s,\n  files: [\n' "'$version'"
        printf '%s\n' "$files" | sed "s/.*/    '&',/"
        printf '  ],\n};\n'
    } >"$dir/pkg/offline.js"
    say "offline copy: $(printf '%s\n' "$files" | wc -l) files, version $version ($dir/pkg/offline.js)"
}

# The page's module: no benchmark code.
cmd_wasm() {
    build_pkg "$PKG_DIR"
    write_offline_list www
}

cmd_serve() {
    local port=${1:-8000}
    [[ $port =~ ^[0-9]+$ ]] || die "PORT must be a number (got '$port')"
    cmd_wasm
    say "serving www/ at http://127.0.0.1:$port/ (Ctrl-C stops)"
    exec python3 -m http.server "$port" --bind 127.0.0.1 --directory www
}

# What the browser tests need from Debian: Chromium (Playwright drives the system browser;
# it cannot download its own here), python3 for the static server, Node.js and npm; and GNU
# parallel for the test of the README's cluster recipe (tools/cluster/test.sh).
# Installed when missing, as root or through password-less sudo; otherwise the message
# says the one command to run.
ensure_test_packages() {
    local missing=()
    [ -x "${CHROMIUM:-/usr/bin/chromium}" ] || missing+=(chromium)
    command -v python3 >/dev/null || missing+=(python3)
    command -v node >/dev/null || missing+=(nodejs)
    command -v npm >/dev/null || missing+=(npm)
    command -v parallel >/dev/null || missing+=(parallel)
    if [ ${#missing[@]} -gt 0 ]; then
        apt_install "${missing[@]}"
    fi
    local major
    major=$(node -p 'process.versions.node.split(".")[0]')
    [ "$major" -ge 20 ] || die "Node.js $(node --version) is too old for the browser tests (playwright-core needs Node 20 or newer): install Node.js 20 (Debian 12's nodejs package is 18) and run ./build.sh test again"
}

cmd_test() {
    local cargo
    ensure_test_packages
    cargo=$(host_cargo)
    say "native tests: cargo test --release"
    "$cargo" test --release
    say "native CLI: cargo build --release --bin floquet-lab"
    "$cargo" build --release --bin floquet-lab
    say "the cluster recipes (Slurm array, GNU parallel): 4 shards against the whole map"
    FLOQUET_CLI=$ROOT/target/release/floquet-lab bash tools/cluster/test.sh
    cmd_wasm
    if grep -q 'export function bench_' "$PKG_DIR/${CRATE_LIB}.js"; then
        die "the page's module $PKG_DIR exports benchmark functions (it must be built without the bench feature)"
    fi
    say "browser tests (tests/e2e)"
    if [ ! -d tests/e2e/node_modules/playwright-core ] || [ ! -d tests/e2e/node_modules/axe-core ]; then
        say "npm ci in tests/e2e"
        (cd tests/e2e && npm ci --no-audit --no-fund) || die "npm ci in tests/e2e failed"
    fi
    say "function lengths in www/js (at most 60 lines each)"
    node tests/e2e/view-lengths.mjs >/dev/null || { node tests/e2e/view-lengths.mjs | grep -i over; die "a function in www/js is longer than 60 lines"; }
    say "the benchmark driver parses (./build.sh bench runs it; a syntax error would surface only there)"
    node --check tests/e2e/bench.mjs || die "tests/e2e/bench.mjs does not parse"
    say "URL codec fuzz test (10^5 links)"
    node tests/e2e/fuzz-url.mjs 100000
    say "links made before the inflow parameters: the same state, link and request"
    node tests/e2e/old-links.mjs
    say "WebAssembly against native: same steps, FTMs within 1e-12"
    FLOQUET_CLI=$ROOT/target/release/floquet-lab node tests/e2e/determinism.mjs
    FLOQUET_CLI=$ROOT/target/release/floquet-lab node tests/e2e/run.mjs
}

# The page loads its libraries from www/vendor/, committed, so that it runs from any static
# server with no npm and no internet. This refreshes them from the versions pinned in
# tools/vendor/package-lock.json.
cmd_vendor() {
    command -v npm >/dev/null || die "npm is needed to refresh www/vendor (Debian package npm, or Node 20)"
    say "npm ci in tools/vendor"
    (cd tools/vendor && npm ci --no-audit --no-fund >&2) || die "npm ci in tools/vendor failed"
    local src=tools/vendor/node_modules/uplot dst=www/vendor/uplot
    mkdir -p "$dst"
    cp "$src/dist/uPlot.esm.js" "$src/dist/uPlot.min.css" "$src/LICENSE" "$dst/"
    printf 'uPlot %s, copied from npm by ./build.sh vendor (tools/vendor/package-lock.json)\n' \
        "$(sed -n 's/^ *"version": "\(.*\)",/\1/p' "$src/package.json" | head -1)" >"$dst/VERSION"
    say "wrote $dst ($(cat "$dst/VERSION"))"
}

cmd_bench() {
    local cargo out=BENCHMARKS.md
    # Every figure of BENCHMARKS.md names the commit that reproduces it: a tree with changes
    # is refused, or (FLOQUET_BENCH_DIRTY=1) measured into target/bench/ only.
    local status
    git -C "$ROOT" rev-parse --is-inside-work-tree >/dev/null 2>&1 && status=$(git -C "$ROOT" status --porcelain) \
        || status="not a git work tree (no commit to name)"
    if [ -n "$status" ]; then
        local first
        first=$(printf '%s\n' "$status" | head -1)
        [ "${FLOQUET_BENCH_DIRTY:-0}" = 1 ] \
            || die "BENCHMARKS.md must name a commit that reproduces it, and this tree has changes ($first …): commit them, or set FLOQUET_BENCH_DIRTY=1 to write target/bench/BENCHMARKS.md instead"
        out=target/bench/BENCHMARKS.md
        say "uncommitted changes: the report goes to $out, not BENCHMARKS.md"
    fi
    cargo=$(host_cargo)
    say "native CLI: cargo build --release --bin floquet-lab"
    "$cargo" build --release --bin floquet-lab
    cmd_wasm
    say "the bench page's module (with the benchmarks): $BENCH_PKG_DIR"
    build_pkg "$BENCH_PKG_DIR" bench
    command -v node >/dev/null || die "node is needed for the browser benchmarks (Debian package nodejs, or Node 20)"
    if [ ! -d tests/e2e/node_modules/playwright-core ] || [ ! -d tests/e2e/node_modules/axe-core ]; then
        say "npm ci in tests/e2e"
        (cd tests/e2e && npm ci --no-audit --no-fund) || die "npm ci in tests/e2e failed"
    fi
    mkdir -p target/bench
    say "native benchmarks: floquet-lab bench $* (calibration first; several minutes)"
    target/release/floquet-lab bench "$@" > target/bench/native.json
    say "browser benchmarks (tests/e2e/bench.mjs), then $out"
    node tests/e2e/bench.mjs --native target/bench/native.json --out "$out"
}

case ${1:-} in
    wasm) cmd_wasm ;;
    vendor) cmd_vendor ;;
    bench) shift; cmd_bench "$@" ;;
    serve) shift; cmd_serve "$@" ;;
    offline) shift; write_offline_list "${1:-www}" ;;
    test) cmd_test ;;
    tools) ensure_wasm_bindgen ;;
    -h | --help | help) usage 0 ;;
    '') usage ;;
    *) printf 'build.sh: unknown command %s\n' "$1" >&2; usage ;;
esac

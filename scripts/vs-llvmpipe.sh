#!/usr/bin/env bash
# illume against Mesa's llvmpipe, side by side, in one run (issue 15).
#
# Builds the reference renderer glref (shared/peers/glref: OSMesa + llvmpipe, the lecture's
# lighting in GLSL) into target/glref and illume in release mode, then runs
# `illume bench --vs-llvmpipe`, which renders the standard teapot scene and a generated
# small-triangle relief (about 70k triangles, 20% of 1920×1080) in flat, Gouraud and Phong
# shading through both, compares the images, and times them interleaved (2 threads each
# unless --threads is given). Results are printed as Markdown tables (docs/performance.md).
#
# Usage: scripts/vs-llvmpipe.sh [illume bench flags, e.g. --rounds 6 --frames 10]
# Environment: GLREF_SRC (glref's sources; default ../shared/peers/glref from the repository).
# Needs a C compiler, pkg-config and libosmesa6-dev (installed with apt-get when run as root).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
src=${GLREF_SRC:-}
if [ -z "$src" ]; then
  for c in "$root/../shared/peers/glref" "$root/../../shared/peers/glref"; do
    if [ -f "$c/glref.c" ]; then src=$c; break; fi
  done
fi
if [ -z "$src" ] || [ ! -f "$src/glref.c" ]; then
  echo "vs-llvmpipe: glref's sources not found; set GLREF_SRC" >&2
  exit 2
fi
if ! pkg-config --exists osmesa 2>/dev/null; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    apt-get install -y build-essential pkg-config libosmesa6-dev >&2 ||
      { apt-get update >&2 && apt-get install -y build-essential pkg-config libosmesa6-dev >&2; }
  else
    echo "vs-llvmpipe: OSMesa is missing: apt-get install build-essential pkg-config libosmesa6-dev" >&2
    exit 2
  fi
fi
mkdir -p "$root/target/glref"
cp "$src/glref.c" "$src/Makefile" "$root/target/glref/"
make -s -C "$root/target/glref" glref >&2
(cd "$root" && cargo build --release -p illume >&2)
exec "$root/target/release/illume" bench --vs-llvmpipe "$root/target/glref/glref" "$@"

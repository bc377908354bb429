#!/usr/bin/env bash
# Fresh machine to first picture: install dependencies, build, and render the
# built-in Cornell box with the default method (global ray-bundles) to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release --target raybundle
mkdir -p out
build/release/apps/raybundle render cornell --iterations 500 -o out/cornell.exr --png out/cornell.png "$@"
echo "quickstart: wrote out/cornell.exr and out/cornell.png"

# Sourced by the bench scripts of this folder: strict mode, the repository root as the
# working directory (`$root`), a release build of ctask, and a temporary directory (`$work`)
# removed on exit.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
cargo build --release -q -p ctask-cli
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

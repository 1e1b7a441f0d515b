#!/usr/bin/env bash
# The episode viewer in headless Chromium: installs what it needs on a fresh Debian machine
# (Debian's chromium; Playwright and Pillow from PyPI; Playwright drives /usr/bin/chromium, so no
# browser is downloaded), builds the binary, runs viewer_test.py.
set -euo pipefail
cd "$(dirname "$0")/../../../.."

if [ ! -x /usr/bin/chromium ]; then
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y chromium fonts-dejavu-core
fi
if ! python3 -c "import playwright, PIL" 2>/dev/null; then
  python3 -m pip install --quiet playwright pillow
fi
cargo build --locked -p fusionnav-cli
python3 crates/fusionnav-viz/tests/browser/viewer_test.py --bin "${CARGO_TARGET_DIR:-target}/debug/fusionnav" "$@"

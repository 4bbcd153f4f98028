#!/usr/bin/env bash
# The web page's end-to-end test in headless Chromium against a real server.
#   tests/browser/run.sh PATH/TO/pitwall-server
# Installs what it needs: Debian's chromium (apt) and the pinned playwright-core (npm ci).
# No browser is downloaded by npm: playwright-core drives /usr/bin/chromium.
set -euo pipefail

if [ $# -lt 1 ] || [ ! -x "$1" ]; then
  echo "usage: $0 PATH/TO/pitwall-server" >&2
  exit 2
fi
server="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
here="$(cd "$(dirname "$0")" && pwd)"
export PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 DEBIAN_FRONTEND=noninteractive

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo --preserve-env=DEBIAN_FRONTEND "$@"; fi
}

# playwright-core is pinned to 1.61.1, the newest release whose engines include node 18: Debian 12
# ships node 18.20 (and npm 9.2), and the test must pass on what Debian ships.
need_apt=()
[ -x /usr/bin/chromium ] || need_apt+=(chromium)
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then need_apt+=(nodejs npm); fi
if [ ${#need_apt[@]} -gt 0 ]; then
  echo "browser test: installing ${need_apt[*]} with apt-get" >&2
  as_root apt-get update -q
  as_root apt-get install -y -q --no-install-recommends "${need_apt[@]}"
fi
node_major="$(node -p 'process.versions.node.split(".")[0]')"
if [ "$node_major" -lt 18 ]; then
  echo "browser test: node $(node --version) found, playwright-core 1.61 needs node >= 18" >&2
  exit 1
fi

# A relative screenshot path means one relative to where the script was called from.
for var in PITWALL_SCREENSHOT PITWALL_COMPARE_SCREENSHOT PITWALL_ANALYSIS_SCREENSHOT; do
  if [ -n "${!var:-}" ]; then export "$var=$(realpath -m "${!var}")"; fi
done

cd "$here"
npm ci --no-audit --no-fund --loglevel=error
PITWALL_SERVER="$server" exec node --test --test-reporter=spec web_page.test.mjs

#!/usr/bin/env bash
# Regenerates the vendored client (cfplan_client/generated) from the repository's
# openapi/openapi.json with the pinned openapi-python-client. Run it after every change of the
# API; tests/clients.rs fails while the vendored copy differs from what this writes.
#
#   clients/python/regenerate.sh            # uses $CFPLAN_PYTHON, else target/ci-venv, else python3
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
version=0.29.1 # keep in step with .ci/run
py="${CFPLAN_PYTHON:-}"
if [ -z "$py" ]; then
  if [ -x "$repo/target/ci-venv/bin/python" ]; then py="$repo/target/ci-venv/bin/python"; else py=python3; fi
fi
have="$("$py" -m openapi_python_client --version 2>/dev/null || true)"
case "$have" in
  *" $version"*) ;;
  *) echo "regenerate.sh needs openapi-python-client $version in $py (found: ${have:-none});" >&2
     echo "  $py -m pip install openapi-python-client==$version" >&2
     exit 1 ;;
esac
"$py" -m openapi_python_client generate \
  --path "$repo/openapi/openapi.json" \
  --output-path "$here/cfplan_client/generated" \
  --config "$here/openapi-python-client.yaml" \
  --meta none --overwrite

#!/usr/bin/env bash
# `make run`: with a display, the model in RViz; without one, the model's summary.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -n "${DISPLAY:-}" ]; then
  exec roslaunch hri_assembly_task view_model.launch
fi
exec python scripts/model_summary

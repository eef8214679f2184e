#!/usr/bin/env bash
# Make build/.src/hri_assembly_task, the catkin workspace's view of the package: a directory of
# links to the package's top-level entries (not one link to the package itself, which would make
# a loop through build/ that roslaunch's search would walk forever). Its name starts with a dot so
# that roslaunch and rostest, which skip such folders, find each launch and test file once.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
pkg="$root/build/.src/hri_assembly_task"
mkdir -p "$pkg"
# Drop links to entries that no longer exist.
find "$pkg" -maxdepth 1 -type l ! -exec test -e {} \; -delete
for entry in "$root"/* "$root"/.ci; do
  name="$(basename "$entry")"
  case "$name" in build|results|test_artifacts) continue ;; esac
  [ -e "$entry" ] || continue
  ln -sfn "$entry" "$pkg/$name"
done

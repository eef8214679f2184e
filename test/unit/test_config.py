"""The configuration file itself: valid YAML without duplicated keys (a merge can leave one, and
YAML silently keeps the last)."""

import yaml

from hri_assembly_task.config import package_path


class _StrictLoader(yaml.SafeLoader):
    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            assert key not in seen, f"duplicate key {key!r} at line {key_node.start_mark.line + 1}"
            seen.add(key)
        return super().construct_mapping(node, deep)


def test_no_duplicate_keys():
    """Every YAML file in config/ loads with no key repeated in any mapping."""
    files = sorted(package_path("config").glob("*.yaml"))
    assert files
    for path in files:
        with open(path, encoding="utf-8") as f:
            yaml.load(f, Loader=_StrictLoader)

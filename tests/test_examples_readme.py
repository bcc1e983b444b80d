"""examples/README.md lists exactly the example files, and every example says its verdict.

The table's contents are written by `benchmarks/examples_table.py` (minutes of certify
runs, too slow for a test); this test only fails when a file is added to examples/ or
removed from it without the table being regenerated, or when an example's header comment
does not say what certify finds."""

import re

from conftest import EXAMPLES

BEGIN, END = "<!-- examples-table -->", "<!-- /examples-table -->"


def table_files() -> list[str]:
    text = (EXAMPLES / "README.md").read_text(encoding="utf-8")
    assert BEGIN in text and END in text, "examples/README.md lost its table markers"
    table = text.split(BEGIN, 1)[1].split(END, 1)[0]
    rows = [line for line in table.splitlines() if line.startswith("| [")]
    return [re.match(r"\| \[([^\]]+)\]", row).group(1) for row in rows]


def test_table_lists_exactly_the_examples():
    on_disk = sorted(p.relative_to(EXAMPLES).as_posix() for p in EXAMPLES.rglob("*.yaml"))
    listed = table_files()
    assert len(listed) == len(set(listed)), "a file is listed twice"
    missing = sorted(set(on_disk) - set(listed))
    extra = sorted(set(listed) - set(on_disk))
    assert not missing and not extra, (
        f"examples/README.md is out of date (missing {missing}, no longer present {extra}): "
        "run python benchmarks/examples_table.py")


def test_every_example_header_states_certifys_verdict():
    for path in sorted(EXAMPLES.rglob("*.yaml")):
        header = []
        for line in path.read_text(encoding="utf-8").splitlines():
            if not line.startswith("#"):
                break
            header.append(line)
        assert header, f"{path.name}: no header comment"
        assert "certify" in " ".join(header), f"{path.name}: the header does not say what certify finds"

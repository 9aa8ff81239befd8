#!/usr/bin/env python3
"""ctest composing_doc_in_sync: every cpp block of docs/composing.md appears, line for line
(indented by two spaces, as the test cases indent them), in tests/test_composing*.cpp, so that
the page's code is what the tests compile and run."""
import pathlib
import re
import sys

doc, test_dir = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
tests = "".join(p.read_text() for p in sorted(test_dir.glob("test_composing*.cpp")))
blocks = re.findall(r"```cpp\n(.*?)```", doc.read_text(), re.S)
if not blocks:
    sys.exit(f"no cpp block in {doc}")
for i, block in enumerate(blocks, 1):
    indented = "\n".join("  " + line if line.strip() else "" for line in block.rstrip("\n").split("\n"))
    if indented not in tests:
        sys.exit(f"cpp block {i} of {doc} is not in {test_dir}/test_composing*.cpp as it is: "
                 "update the test (or the page) so that they agree")
print(f"{len(blocks)} cpp blocks of {doc} found in the tests")

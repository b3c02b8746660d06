#!/usr/bin/env python3
"""The include graph runs one way: study/ -> kernel/ -> sdk/ (README, "Architecture").
Fails naming each file that includes a header of a layer above its own, a kernel file that includes nlohmann/json directly, a plugin or SDK example that includes
anything but the SDK, or a relative include that climbs out of its folder."""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
layers = ["sdk", "kernel", "study"]
headers = {l: {p.name for p in (root / "core" / l / "include" / "pelletdem").glob("*.hpp")}
           for l in layers}
include = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
problems = []


def check(path, allowed, no_json=False):
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        m = include.match(line)
        if not m:
            continue
        name = m.group(1)
        where = f"{path.relative_to(root)}:{n}"
        if ".." in pathlib.PurePosixPath(name).parts:
            problems.append(f"{where}: relative include {name}")
        if no_json and name.startswith("nlohmann/"):
            problems.append(f"{where}: the kernel includes {name} (JSON belongs to study/)")
        if name.startswith("pelletdem/"):
            header = name[len("pelletdem/"):]
            owner = next((l for l in layers if header in headers[l]), None)
            if owner is None:
                problems.append(f"{where}: {name} is no header of core/")
            elif owner not in allowed:
                problems.append(f"{where}: includes {name} of {owner}/, above its layer")


for i, layer in enumerate(layers):
    for path in sorted((root / "core" / layer).rglob("*")):
        if path.suffix in (".hpp", ".cpp", ".in"):
            check(path, layers[: i + 1], no_json=(layer == "kernel"))
for folder in ("plugins", "examples"):
    for path in sorted((root / folder).rglob("*")):
        if path.suffix in (".hpp", ".cpp"):
            check(path, ["sdk"])
total = sum(1 for _ in (root / "core").rglob("*.[ch]pp"))
if problems:
    print("\n".join(problems))
    sys.exit(1)
print(f"include layers: {total} core files, plugins and examples follow study -> kernel -> sdk")

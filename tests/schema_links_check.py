#!/usr/bin/env python3
"""The scenario schema links the built-in plugins' parameter schemas (schemas/plugins/), so a
JSON Schema tool other than pelletdem -- here Debian's python3-jsonschema, draft-07 -- checks
`params` too: every schema is a valid draft-07 schema, every built-in plugin is linked, every
shipped scenario validates, and a wrong value inside bond, contact, generator or geometry
params is flagged at its own path by the schemas alone.
Usage: schema_links_check.py REPO_ROOT"""
import copy
import json
import pathlib
import sys

import jsonschema

root = pathlib.Path(sys.argv[1])
schemas = root / "schemas"
scenario_schema = json.loads((schemas / "scenario.schema.json").read_text())
plugins = {f.name: json.loads(f.read_text()) for f in sorted((schemas / "plugins").glob("*.json"))}
assert len(plugins) >= 6, sorted(plugins)

for name, schema in [("scenario.schema.json", scenario_schema), *plugins.items()]:
    jsonschema.Draft7Validator.check_schema(schema)
    if name != "scenario.schema.json":
        assert schema["$id"] == "https://pelletdem.org/schemas/plugins/" + name, name

text = json.dumps(scenario_schema)
for name in plugins:
    assert f'"$ref": "plugins/{name}"' in text, f"the scenario schema does not link {name}"

resolver = jsonschema.RefResolver(
    base_uri=scenario_schema["$id"], referrer=scenario_schema,
    store={s["$id"]: s for s in plugins.values()})
validator = jsonschema.Draft7Validator(scenario_schema, resolver=resolver)

shipped = [f for d in ("scenarios", "examples") for f in sorted((root / d).rglob("*.json"))]
scenarios = {f: json.loads(f.read_text()) for f in shipped}
scenarios = {f: d for f, d in scenarios.items() if isinstance(d, dict) and "materials" in d}
assert len(scenarios) >= 40, len(scenarios)
for f, doc in scenarios.items():
    errors = list(validator.iter_errors(doc))
    assert not errors, f"{f}: {errors[0].message} at {list(errors[0].absolute_path)}"


def flagged_at(doc, path):
    """The schemas alone find an error at `path` (a list of keys)."""
    paths = [list(e.absolute_path) for e in validator.iter_errors(doc)]
    assert any(p[:len(path)] == path for p in paths), f"nothing flagged at {path}: {paths}"


pellet = json.loads((root / "scenarios/paper/tmw_961_uniaxial_crm1.2.json").read_text())
bad = copy.deepcopy(pellet)
bad["bond"]["params"]["tensile_strength"] = -1.0
flagged_at(bad, ["bond", "params", "tensile_strength"])
bad = copy.deepcopy(pellet)
bad["bond"]["params"]["tensile_strenght"] = 3.5e7  # a misspelt key
flagged_at(bad, ["bond", "params"])
bad = copy.deepcopy(pellet)
bad["contact"]["params"] = {"no_such_key": 1}
flagged_at(bad, ["contact", "params"])
bad = copy.deepcopy(pellet)
bad["particles"]["generator"]["params"]["porosity"] = 1.5
flagged_at(bad, ["particles", "generator", "params", "porosity"])
with_plane = json.loads((root / "scenarios/default.json").read_text())
plane = next(i for i, g in enumerate(with_plane["geometry"]) if g["model"] == "plane")
with_plane["geometry"][plane]["params"]["normal"] = "up"
flagged_at(with_plane, ["geometry", plane, "params", "normal"])
# The parallel bond's own schema applies under its own name, not the beam's.
parallel = copy.deepcopy(pellet)
parallel["bond"] = {"model": "parallel_bond", "contact_radius_multiplier": 1.2,
                    "params": {}}
beam_only = set(plugins["timoshenko_beam.schema.json"]["properties"]) - set(
    plugins["parallel_bond.schema.json"]["properties"])
if beam_only:
    parallel["bond"]["params"][sorted(beam_only)[0]] = 1.0
    flagged_at(parallel, ["bond", "params"])
print(f"schema links: {len(plugins)} plugin schemas linked, {len(scenarios)} scenarios valid")

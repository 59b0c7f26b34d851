#!/usr/bin/env python3
"""The public API is what is installed: every header of sdk/lumis/<target>/ outside a detail/
folder. This checks the rules that keep it small and honest (docs/design.md):

- a public header includes no detail header (an installed header would not compile);
- a public header includes only what its target links PUBLIC: the standard library, GLM and
  OpenCV's core module for lumis::core, plus OpenSceneGraph for lumis::scene and lumis::lua
  (OpenMesh, tinygltf, EGL, the rest of OpenCV and Lua are PRIVATE);
- no public header includes a Lua header: the C API stays in lumis/lua/ sources and detail/;
- layers point down: no core file (header or source) includes a scene header, OSG or GL, and no
  core or scene file includes a lumis::lua header or Lua;
- the umbrella header <lumis/TARGET.hpp> includes exactly the target's public headers.
Usage: check_public_headers.py REPO_ROOT   (exit 1, listing every violation)
"""
import re
import sys
from pathlib import Path

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
# What a public header of each target may include besides lumis headers of its own or lower targets.
PUBLIC_DEPENDENCIES = {
    "core": (r"glm/", r"opencv2/core/(mat|matx|types)\.hpp$"),
    "scene": (r"glm/", r"opencv2/core/(mat|matx|types)\.hpp$", r"osg[A-Za-z]*/"),
    "lua": (r"glm/", r"opencv2/core/(mat|matx|types)\.hpp$", r"osg[A-Za-z]*/"),
}
LOWER = {"core": ("core",), "scene": ("core", "scene"), "lua": ("core", "scene", "lua")}
LUA_HEADER = re.compile(r"^(lua\.h|lauxlib\.h|lualib\.h|luaconf\.h|lua\.hpp|lua5\.\d/.*)$")


def is_standard(name: str) -> bool:
    return "/" not in name and "." not in name  # <vector>, <cstdint>


def main() -> int:
    root = Path(sys.argv[1]).resolve()
    sdk = root / "sdk"
    problems = []
    for target in ("core", "scene", "lua"):
        folder = sdk / "lumis" / target
        public = sorted(p for p in folder.rglob("*.hpp") if "detail" not in p.relative_to(folder).parts)
        for header in public:
            rel = header.relative_to(sdk).as_posix()
            for name in INCLUDE.findall(header.read_text(encoding="utf-8")):
                if name.startswith("lumis/"):
                    if "/detail/" in name:
                        problems.append(f"{rel}: a public header includes the detail header <{name}>")
                    elif name.split("/")[1].removesuffix(".hpp") not in LOWER[target]:
                        problems.append(f"{rel}: includes <{name}>, which is above lumis::{target}")
                elif LUA_HEADER.match(name):
                    problems.append(f"{rel}: includes the Lua header <{name}>; Lua is PRIVATE to lumis::lua "
                                    "(keep the C API in its sources and detail/)")
                elif not is_standard(name) and not any(re.match(p, name) for p in PUBLIC_DEPENDENCIES[target]):
                    problems.append(f"{rel}: includes <{name}>, which lumis::{target} does not link PUBLIC")
        umbrella = sdk / "lumis" / f"{target}.hpp"
        listed = set(INCLUDE.findall(umbrella.read_text(encoding="utf-8")))
        expected = {p.relative_to(sdk).as_posix() for p in public}
        for name in sorted(expected - listed):
            problems.append(f"lumis/{target}.hpp: does not include the public header <{name}>")
        for name in sorted(listed - expected - {f"lumis/{t}.hpp" for t in LOWER[target] if t != target}):
            problems.append(f"lumis/{target}.hpp: includes <{name}>, which is not a public header of lumis::{target}")
    for source in sorted((sdk / "lumis" / "core").rglob("*.[ch]pp")):
        for name in INCLUDE.findall(source.read_text(encoding="utf-8")):
            if name.startswith(("lumis/scene", "osg", "GL/", "EGL/", "OpenThreads/")):
                problems.append(f"{source.relative_to(sdk).as_posix()}: core includes <{name}> (layers point down)")
    for source in sorted([*(sdk / "lumis" / "core").rglob("*.[ch]pp"), *(sdk / "lumis" / "scene").rglob("*.[ch]pp")]):
        for name in INCLUDE.findall(source.read_text(encoding="utf-8")):
            if name.startswith("lumis/lua") or LUA_HEADER.match(name):
                problems.append(f"{source.relative_to(sdk).as_posix()}: includes <{name}>, above its layer (lua is on top)")
    for line in problems:
        print(line)
    print(f"check_public_headers: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

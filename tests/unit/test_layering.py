"""The dependency rule of the source tree, checked on its #include lines.

idl -> common -> the process folders -> deploy: no header of a lower layer
includes one of a higher layer, and nothing the planner PC builds reaches
the CAN layer, directly or through the node runtime. The source root is
VIL_SOURCE_DIR, or the one this file is in.
"""
import os
import re
import sys
import unittest

ROOT = os.environ.get("VIL_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SOURCE_SUFFIXES = (".hpp", ".cpp", ".h")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
LAYER = {"idl": 0, "common": 1, "twin_env": 2, "planner_pc": 2, "actuator_unit": 2, "deploy": 3}


def sources():
    for top in LAYER:
        for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
            for f in files:
                if f.endswith(SOURCE_SUFFIXES):
                    yield os.path.join(dirpath, f)


def include_dirs():
    out = []
    for dirpath, dirs, _ in os.walk(ROOT):
        if os.path.relpath(dirpath, ROOT).split(os.sep)[0] in ("build", ".git"):
            dirs[:] = []
            continue
        if os.path.basename(dirpath) == "include":
            out.append(dirpath)
    return out


def resolve(name, including_file, dirs):
    for d in [os.path.dirname(including_file)] + dirs:
        path = os.path.join(d, name)
        if os.path.isfile(path):
            return os.path.normpath(path)
    return None  # a system header, or one generated at build time (the IDL's, the DBC codec's)


def top_folder(path):
    return os.path.relpath(path, ROOT).split(os.sep)[0]


class Layering(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dirs = include_dirs()
        cls.includes = {}
        for path in sources():
            with open(path, encoding="utf-8") as f:
                names = INCLUDE.findall(f.read())
            cls.includes[os.path.normpath(path)] = [r for r in (resolve(n, path, cls.dirs) for n in names) if r]

    def closure(self, path):
        seen, todo = set(), [path]
        while todo:
            p = todo.pop()
            for q in self.includes.get(p, []):
                if q not in seen:
                    seen.add(q)
                    todo.append(q)
        return seen

    def test_no_header_includes_a_higher_layer(self):
        bad = []
        for path, targets in self.includes.items():
            for t in targets:
                if LAYER.get(top_folder(t), 0) > LAYER[top_folder(path)]:
                    bad.append(f"{os.path.relpath(path, ROOT)} -> {os.path.relpath(t, ROOT)}")
        self.assertEqual(bad, [])

    def test_the_process_folders_do_not_include_each_other(self):
        processes = ("twin_env", "planner_pc", "actuator_unit")
        bad = []
        for path, targets in self.includes.items():
            for t in targets:
                if top_folder(path) in processes and top_folder(t) in processes and top_folder(t) != top_folder(path):
                    bad.append(f"{os.path.relpath(path, ROOT)} -> {os.path.relpath(t, ROOT)}")
        self.assertEqual(bad, [])

    def test_nothing_of_the_planner_reaches_the_can_layer(self):
        can = (os.path.join(ROOT, "common", "can") + os.sep, os.path.join(ROOT, "common", "node_can") + os.sep)
        bad = []
        for path in self.includes:
            if top_folder(path) != "planner_pc":
                continue
            for t in self.closure(path):
                if t.startswith(can):
                    bad.append(f"{os.path.relpath(path, ROOT)} reaches {os.path.relpath(t, ROOT)}")
        self.assertEqual(bad, [])

    def test_the_lockstep_protocol_needs_no_middleware(self):
        lockstep = os.path.join(ROOT, "common", "lockstep")
        files = [p for p in self.includes if p.startswith(lockstep + os.sep)]
        self.assertTrue(files)
        for path in files:
            for t in self.closure(path):
                self.assertTrue(t.startswith((lockstep, os.path.join(ROOT, "common", "core"))), t)
            with open(path, encoding="utf-8") as f:
                self.assertNotIn("fastdds", f.read().lower(), path)

    def test_the_rule_sees_the_includes(self):
        runtime = os.path.join(ROOT, "common", "node", "src", "node_runtime.cpp")
        self.assertIn(os.path.join(ROOT, "common", "dds", "include", "vil", "dds", "participant.hpp"),
                      self.closure(runtime))


if __name__ == "__main__":
    unittest.main()

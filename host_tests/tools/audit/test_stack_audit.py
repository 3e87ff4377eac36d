"""Tests of tools/audit/stack_audit.py on synthetic .ci call graphs (no ELF needed: the
disassembly step is given a synthetic listing through a fake objdump: by default one label per
.ci node, i.e. every function is linked)."""
import os
import re
import subprocess
import sys
import tempfile
import textwrap
import unittest

TOOL = os.path.join(sys.argv[1], "stack_audit.py")


def node(title, size, kind="static"):
    return f'node: {{ title: "{title}" label: "{title}\\nfile.cpp:1:1\\n{size} bytes ({kind})" }}\n'


def edge(a, b):
    return f'edge: {{ sourcename: "{a}" targetname: "{b}" }}\n'


class StackAudit(unittest.TestCase):
    def run_tool(self, ci_text, extra=(), indirect="", disasm=None):
        if disasm is None:  # every .ci node is linked (symbol = title without a "<file>:" prefix)
            titles = re.findall(r'node: \{ title: "([^"]+)"', ci_text)
            disasm = "".join(f"00000000 <{t.rsplit(':', 1)[-1]}>:\n" for t in titles)
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "a.cpp.ci"), "w") as f:
                f.write('graph: { title: "a.cpp"\n' + ci_text + "}\n")
            with open(os.path.join(d, "listing.txt"), "w") as f:
                f.write(disasm)
            objdump = os.path.join(d, "objdump")
            with open(objdump, "w") as f:
                f.write(f"#!/bin/sh\ncat {os.path.join(d, 'listing.txt')}\n")
            os.chmod(objdump, 0o755)
            ind = os.path.join(d, "ind.txt")
            with open(ind, "w") as f:
                f.write(indirect)
            elf = os.path.join(d, "img.elf")
            open(elf, "w").close()
            r = subprocess.run([sys.executable, TOOL, "--elf", elf, "--ci-dir", d, "--objdump", objdump,
                                "--indirect", ind, "--stack-size", "1000", "--entry", "main", *extra],
                               capture_output=True, text=True)
            return r.returncode, r.stdout + r.stderr

    def test_deepest_path_is_summed(self):
        rc, out = self.run_tool(node("main", 16) + node("f", 32) + node("g", 100) + node("h", 8)
                                + edge("main", "f") + edge("main", "g") + edge("f", "h"))
        self.assertEqual(rc, 0, out)
        self.assertIn("| `main` | 116 |", out)

    def test_recursion_fails(self):
        rc, out = self.run_tool(node("main", 16) + node("f", 32) + edge("main", "f") + edge("f", "main"))
        self.assertEqual(rc, 1)
        self.assertIn("recursion", out)

    def test_unbounded_dynamic_frame_fails(self):
        rc, out = self.run_tool(node("main", 16) + node("f", 32, "dynamic") + edge("main", "f"))
        self.assertEqual(rc, 1)
        self.assertIn("dynamic (unbounded) frame in f", out)

    def test_unresolved_indirect_call_fails_and_annotation_resolves_it(self):
        ci = node("main", 16) + node("cb", 40) + edge("main", "__indirect_call")
        rc, out = self.run_tool(ci)
        self.assertEqual(rc, 1)
        self.assertIn("unresolved indirect call in main", out)
        rc, out = self.run_tool(ci, indirect="^main$ : cb\n")
        self.assertEqual(rc, 0, out)
        self.assertIn("| `main` | 56 |", out)

    def test_bound_above_stack_size_fails(self):
        rc, out = self.run_tool(node("main", 2000))
        self.assertEqual(rc, 1)
        self.assertIn("exceeds the configured stack", out)

    def test_unknown_entry_point_fails(self):
        rc, out = self.run_tool(node("main", 16), extra=("--task", "nowhere"))
        self.assertEqual(rc, 1)
        self.assertIn("entry point nowhere not found", out)

    def test_indirect_target_not_linked_is_skipped(self):
        ci = node("main", 16) + node("cb", 40) + node("other", 400) + edge("main", "__indirect_call")
        listing = "00000000 <main>:\n00000010 <cb>:\n"  # "other" is not in this image
        rc, out = self.run_tool(ci, indirect="^main$ : cb other\n", disasm=listing)
        self.assertEqual(rc, 0, out)
        self.assertIn("| `main` | 56 |", out)

    def test_ci_callee_not_linked_is_a_note(self):
        rc, out = self.run_tool(node("main", 16) + edge("main", "__aeabi_ldivmod"))
        self.assertEqual(rc, 0, out)
        self.assertIn("__aeabi_ldivmod (named in the .ci of main) is not linked", out)

    def test_calls_of_the_linked_code_are_added(self):
        # The .ci of main names no callee, the linked code calls a libgcc helper (push of 3 regs).
        listing = ("00000000 <main>:\n   0:\tbl\t20 <__aeabi_uldivmod>\n"
                   "00000020 <__aeabi_uldivmod>:\n  20:\tpush\t{r4, r5, lr}\n")
        rc, out = self.run_tool(node("main", 16), disasm=listing)
        self.assertEqual(rc, 0, out)
        self.assertIn("| `main` | 28 |", out)

    def test_file_local_function_is_resolved(self):
        # .ci names file-local functions "<file>:<symbol>"; the ELF and the rules use the symbol.
        ci = node("main", 16) + node("/src/a.cpp:_ZN12_GLOBAL__N_12cbEv", 24) + edge("main", "__indirect_call")
        rc, out = self.run_tool(ci, indirect="^main$ : _ZN12_GLOBAL__N_12cbEv\n")
        self.assertEqual(rc, 0, out)
        self.assertIn("| `main` | 40 |", out)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=1)

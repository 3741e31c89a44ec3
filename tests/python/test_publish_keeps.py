"""scripts/publish-results replaces docs/results/ with the folders it publishes: what it does not write (the
hand-written discussion, another study's folder such as docs/results/friction) must be carried over, never
deleted. Checks `unpublished`, the list the script copies into its stage before it replaces the folder."""
import importlib.machinery
import importlib.util
import os
import sys
import tempfile

script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "publish-results")
loader = importlib.machinery.SourceFileLoader("publish_results", script)
spec = importlib.util.spec_from_loader("publish_results", loader)
pr = importlib.util.module_from_spec(spec)
loader.exec_module(pr)

with tempfile.TemporaryDirectory() as out:
    for d in ("one09", "ref36", "held09_s375", "friction", "notes"):
        os.makedirs(os.path.join(out, d))
    for f in ("claims.md", "held_sweep.png", "discussion.md", "extra.txt"):
        open(os.path.join(out, f), "w").close()
    got = pr.unpublished(out, ["one09", "ref36", "held09_s375"])
    want = ["discussion.md", "extra.txt", "friction", "notes"]
    if got != want:
        sys.exit(f"unpublished gave {got}, want {want}")
    # A sweep point the campaign no longer has is the script's to drop (it rewrites the sweep), not kept.
    if "held09_s375" in pr.unpublished(out, ["one09"]):
        sys.exit("a held-pair sweep folder was listed as another study's")
print("ok")

# RESULTS.md: the campaign's sections are rewritten, another study's kept as they were.
old = "# Results\n\nhead\n\n## The runs\n\nold runs\n\n## Beyond the paper: friction (issue 25)\n\nμ text\n"
new = "# Results\n\nnew head\n\n## The runs\n\nnew runs\n"
got = pr.other_sections(old, new)
if got != ["## Beyond the paper: friction (issue 25)\n\nμ text\n"]:
    sys.exit(f"other_sections gave {got!r}")
if pr.other_sections(new, new):
    sys.exit("a section the new text has was kept twice")
print("ok: RESULTS.md sections")

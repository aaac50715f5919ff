#!/usr/bin/python3
"""Every committed figure wider than one journal column has a one-column variant beside it.

    /usr/bin/python3 tests/one_column_figures_test.py     exit 1 on any failure

For each results/figures/*.pdf whose page (its MediaBox) is wider than 3.5 in (252 pt), a
<stem>-1col.pdf beside it at most 252 pt wide; and every committed -1col PDF with no text under
7 pt as printed (tools/figure_check.py's measure of the file). Reads the committed files only:
tools/run.sh draws them.
"""
import glob
import os
import re
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import figure_check as F  # noqa: E402

FIGURES = os.path.join(ROOT, "results", "figures")
ONE_COLUMN_PT = 3.5 * 72
MIN_PT = 7  # plot_style.MIN_PT, without importing matplotlib for it
MEDIA_BOX = re.compile(rb"/MediaBox\s*\[\s*([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s*\]")


def page_width(path):
    """The first page's width in pt (its MediaBox)."""
    with open(path, "rb") as f:
        m = MEDIA_BOX.search(f.read())
    if not m:
        raise AssertionError(f"{path}: no /MediaBox")
    return float(m.group(3)) - float(m.group(1))


def committed():
    return sorted(glob.glob(os.path.join(FIGURES, "*.pdf")))


class OneColumn(unittest.TestCase):
    def test_figures_are_committed(self):
        self.assertTrue(committed(), f"no PDF under {FIGURES}")

    def test_every_wide_figure_has_a_one_column_variant(self):
        missing, wide = [], []
        for pdf in committed():
            stem = os.path.basename(pdf)[:-4]
            if stem.endswith("-1col") or page_width(pdf) <= ONE_COLUMN_PT + 1e-6:
                continue
            one = os.path.join(FIGURES, stem + "-1col.pdf")
            if not os.path.exists(one):
                missing.append(stem)
            elif page_width(one) > ONE_COLUMN_PT + 1e-6:
                wide.append(f"{stem}-1col ({page_width(one):g} pt)")
        self.assertEqual(missing, [], "figures wider than 3.5 in without a <stem>-1col.pdf beside them")
        self.assertEqual(wide, [], f"one-column variants wider than {ONE_COLUMN_PT:g} pt")

    def test_one_column_variants_text_at_least_7_pt(self):
        small = {os.path.basename(p): F.pdf_small_text(p, MIN_PT)
                 for p in committed() if p.endswith("-1col.pdf")}
        self.assertEqual({k: v for k, v in small.items() if v}, {})


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/python3
"""Every figure script renders clean figures, and the defect check finds planted defects.

    /usr/bin/python3 tests/figure_check_test.py WMR     exit 1 on any failure

Runs `wmr compare` of both paper scenarios on both plants, shortened to 10 s (both disturbance
onsets inside) and logged at 50 Hz, draws every tools/plots.py figure and a sweep box plot with
failed draws, and checks: no defect (tools/figure_check.py), text of at least 7 pt as printed,
PDF and PNG for each, PNG at 150 dpi, and the same bytes when drawn again; the README's
two-controller compare draws clean too. The check itself is tested on planted defects.
"""
import os
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import plot_style as S  # noqa: E402
import figure_check as F  # noqa: E402
import matplotlib  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import report_lib as L  # noqa: E402
import wmr_list  # noqa: E402

WMR = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "wmr")
TMP = tempfile.TemporaryDirectory()


def png_dpi(path):
    """The PNG's pHYs resolution in dots per inch (None without the chunk)."""
    with open(path, "rb") as f:
        data = f.read()
    i = data.find(b"pHYs")
    if i < 0:
        return None
    ppm, _, unit = struct.unpack(">IIB", data[i + 4:i + 13])
    return round(ppm * 0.0254) if unit == 1 else None


def chatter_figure(robust):
    t = np.linspace(0, 20, 2001)
    fig, ax = plt.subplots(figsize=(6, 2.5))
    ax.plot(t, 1.2e-4 * np.where(np.arange(len(t)) % 2, 1, -1), color="#D55E00", label="estimate")
    if robust:
        S.robust_ylim(ax, [ax.get_lines()[0].get_ydata()], floor=0.1)
    return fig


class Check(unittest.TestCase):
    """The check finds what it claims to find."""

    def test_chatter_block_found_and_robust_limits_fix_it(self):
        found = F.check(chatter_figure(robust=False))
        self.assertTrue(any("as a block" in d for d in found), found)
        self.assertEqual(F.check(chatter_figure(robust=True)), [])

    def test_legend_over_data_found(self):
        fig, ax = plt.subplots(figsize=(5, 3))
        t = np.linspace(0, 1, 200)
        ax.plot(t, np.ones_like(t), label="flat")  # autoscaled: the line runs through the middle
        ax.legend(loc="center")
        self.assertTrue(any("legend covers line 'flat'" in d for d in F.check(fig)))
        fig2, ax2 = plt.subplots(figsize=(5, 3))
        ax2.bar([0, 1], [1, 2], label="bars")
        ax2.legend(loc="upper right")
        self.assertTrue(any("legend covers bars" in d for d in F.check(fig2)))

    def test_overlapping_tick_labels_found(self):
        fig, ax = S.figure("one", 2.2)
        ax.plot([0, 0.01], [0, 1])
        ax.set_xticks(np.linspace(0, 0.01, 9))
        ax.xaxis.set_major_formatter("{x:.4f}")  # "0.00000.00250.0050..." as noise-delay had it
        fig.tight_layout()
        found = F.check(fig)
        self.assertTrue(any("x tick label '0.0000' and x tick label '0.0013' overlap" in d for d in found), found)
        ax.set_xticks(np.linspace(0, 0.01, 3))
        self.assertEqual(F.check(fig), [])

    def test_rotated_labels_judged_by_their_outline(self):
        fig, ax = S.figure("one", 2.4)
        ax.bar(range(6), np.arange(1, 7))
        ax.set_xticks(range(6))
        # axis-aligned boxes of these overlap; the rotated text does not
        ax.set_xticklabels([f"controller {i}" for i in range(6)], rotation=45, ha="right", rotation_mode="anchor")
        fig.tight_layout()
        self.assertEqual(F.check(fig), [])
        ax.set_xticklabels([f"a much longer controller name {i}" for i in range(6)], rotation=10, ha="right",
                           rotation_mode="anchor")
        fig.tight_layout()
        self.assertTrue(any("overlap" in d for d in F.check(fig)))

    def test_text_into_text_and_under_legend_found(self):
        fig, ax = S.figure("one", 2.4)
        ax.plot([0, 1], [0, 1], label="line")
        ax.text(0.5, 0.1, "a note", transform=ax.transAxes)
        ax.text(0.52, 0.1, "another note", transform=ax.transAxes)
        fig.tight_layout()
        self.assertTrue(any("text 'a note' and text 'another note' overlap" in d for d in F.check(fig)))

    def test_small_text_and_wide_figure_found(self):
        fig, ax = S.figure("one", 2.4)
        ax.plot([0, 1], [0, 1])
        ax.set_title("tiny", fontsize=5)
        fig.tight_layout()
        found = F.check(fig)
        self.assertTrue(any("of 5 pt at the final size" in d and "'tiny'" in d for d in found), found)
        wide, ax = plt.subplots(figsize=(14, 3))  # 8 pt text, printed at 7.16 in: about 4 pt
        ax.plot([0, 1], [0, 1])
        ax.set_xlabel("t [s]", fontsize=8)
        wide.tight_layout()
        found = F.check(wide)
        self.assertTrue(any("14.00 in wide" in d for d in found), found)
        self.assertTrue(any("4.1 pt at the final size" in d and "'t [s]'" in d for d in found), found)
        fig7, ax = S.figure("two", 2.4)
        ax.plot([0, 1], [0, 1])
        ax.set_xlabel("6.5 pt", fontsize=6.5)
        fig7.tight_layout()
        self.assertEqual(F.check(fig7), [])  # the defect is below 6 pt; the presets' own floor is 7
        self.assertTrue(any("6.5 pt" in d for d in F.check(fig7, min_pt=7)))

    def test_pdf_text_measured_as_printed_scripts_included(self):
        with tempfile.TemporaryDirectory() as d:
            fig, ax = S.figure("one", 2.4)
            ax.plot([1, 10, 100], [1, 2, 3])
            ax.set_xscale("log")  # matplotlib's 10^n tick labels: exponents at 7/8 of 7 pt
            ax.set_xlabel("$e_x$ [m]", fontsize=8)  # its subscript at 7/8 of 8 pt: 7 pt
            fig.tight_layout()
            p = os.path.join(d, "f.pdf")
            fig.savefig(p)
            plt.close(fig)
            sizes = F.pdf_text_sizes(p)
            self.assertIn(8.0, sizes)
            self.assertIn(7.0, sizes)
            self.assertTrue(any(6.1 <= k < 6.2 for k in sizes), sizes)
            found = F.pdf_small_text(p, 7)
            self.assertEqual(len(found), 1, found)
            self.assertIn("of 6.1", found[0])
            fig, ax = S.figure("one", 2.4)  # the same with plot_style's tick labels: nothing small
            ax.plot([1, 10, 100], [1, 2, 3])
            ax.set_xscale("log")
            ax.set_xlabel("$e_x$ [m]", fontsize=8)
            S.plain_log_ticks(fig)
            fig.tight_layout()
            fig.savefig(p)
            plt.close(fig)
            self.assertEqual(F.pdf_small_text(p, 7), [])
            wide, ax = plt.subplots(figsize=(14.32, 3))  # printed at 7.16 in: 8 pt text at 4 pt
            ax.plot([0, 1], [0, 1])
            ax.set_xlabel("t [s]", fontsize=8)
            wide.savefig(p)
            plt.close(wide)
            self.assertIn(4.0, F.pdf_text_sizes(p))

    def test_a_path_leaving_its_panel_found(self):
        fig, ax = S.figure("one", 3.0)
        t = np.linspace(0, 2 * np.pi, 200)
        ax.plot(np.sin(2 * t), np.sin(t), label="eight")
        ax.set_aspect("equal", adjustable="datalim")
        fig.tight_layout()
        self.assertEqual([d for d in F.check(fig) if "leaves the panel" in d], [])
        ax.set_aspect("equal", adjustable="box")
        ax.set_ylim(-0.8, 0.8)  # the lobes' tops cut off
        found = F.check(fig)
        self.assertTrue(any("'eight' leaves the panel" in d for d in found), found)
        plt.close(fig)

    def test_cut_off_text_found(self):
        fig, ax = S.figure("one", 2.4)
        ax.plot([0, 1], [0, 1])
        ax.set_xlabel("t [s]")  # no layout: the label hangs below the edge
        self.assertIn("x axis label 't [s]' is cut off by the figure's edge", F.check(fig))

    def test_legend_swatch_unlike_its_curve_found(self):
        t = np.linspace(0, 1, 50)

        def fig_with(handle):
            fig, ax = S.figure("one", 2.4)
            ax.plot(t, t, color="#E69F00", lw=1.0, label="FTDO estimate")
            ax.plot(t, 1 - t, color="k", ls=(0, (4, 2)), label="acting d")
            fig.legend([handle], [handle.get_label()], loc="upper center")
            fig.tight_layout(rect=(0, 0, 1, 0.85))
            return F.check(fig)

        self.assertEqual(fig_with(plt.Line2D([], [], color="#E69F00", lw=1.0, label="FTDO estimate")), [])
        found = fig_with(plt.Line2D([], [], color="0.2", lw=1.0, label="FTDO estimate"))
        self.assertTrue(any("legend entry 'FTDO estimate': swatch colour #333333" in d and "#e69f00" in d
                            for d in found), found)
        found = fig_with(plt.Line2D([], [], color="k", label="acting d"))  # solid, the curve is dashed
        self.assertTrue(any("legend entry 'acting d'" in d and "dashes" in d for d in found), found)
        found = fig_with(plt.Line2D([], [], color="0.2", label="FTDO estimate (controller's colour)"))
        self.assertTrue(any("matches no curve" in d for d in found), found)
        fig, ax = S.figure("one", 2.4)
        ax.bar([0, 1], [1, 2], color="#0072B2", hatch="//", label="bars")
        ax.axvspan(0.2, 0.4, color="0.9", label="window")
        ax.legend(handles=[matplotlib.patches.Patch(color="0.9", label="window"),
                           matplotlib.patches.Patch(facecolor="#0072B2", hatch="//", label="bars")],
                  loc="upper left")
        ax.set_ylim(0, 4)
        fig.tight_layout()
        self.assertEqual(F.check(fig), [])

    def test_empty_panel_found(self):
        fig, axes = plt.subplots(1, 2)
        axes[0].plot([0, 1], [0, 1])
        axes[1].set_title("nothing")
        axes[1].axvline(0.5)  # a marker line is not data
        self.assertEqual(F.check(fig), ["panel 'nothing' is empty"])


def sweep_lines():
    out = []
    rng = np.random.default_rng(1)
    for c in ("ahftsmc", "hsmc"):
        for plant in ("analytic", "mujoco"):
            for d in range(8):
                failed = c == "hsmc" and d < 3
                out.append({"sweep": "t", "controller": c, "plant": plant, "draw": d, "complete": not failed,
                            "failure": "x is not finite" if failed else None,
                            "axes": {a: {"rmse": float(rng.uniform(0.01, 0.1)), "settling_time": 1.0} for a in L.AXES},
                            "primary": {"name": "p", "unit": "m", "from": 5.0, "value": float(rng.uniform(0.001, 0.05))}})
    return out


class Scripts(unittest.TestCase):
    """Every figure of tools/plots.py and tools/sweep_plots.py, on real short runs."""

    @classmethod
    def setUpClass(cls):
        cls.cmp = os.path.join(TMP.name, "cmp")
        subprocess.run([WMR, "compare", os.path.join(ROOT, "configs/paper/line.yaml"),
                        os.path.join(ROOT, "configs/paper/sine.yaml"), "--plants", "analytic,mujoco",
                        "--set", "time.duration=10", "--set", "time.log_period=0.02", "--out", cls.cmp],
                       check=True, capture_output=True)
        cls.lst = wmr_list.load(WMR)
        L.set_controllers(wmr_list.controllers(cls.lst))

    def draw(self, out, scenarios=("paper-line", "paper-sine")):
        """Every figure of the scenarios and a sweep box plot into out; their PNG paths."""
        import plots as P
        os.makedirs(out)
        del S.DEFECTS[:]
        written = []
        for sc in scenarios:
            written += P.scenario_figures(os.path.join(self.cmp, sc), sc, out, self.lst)
        import sweep_plots as SP
        SP.plot(sweep_lines(), "t", os.path.join(out, "sweep.png"), S.controller_styles(self.lst))
        return written + [os.path.join(out, "sweep.png")]

    def test_every_figure_clean_vector_and_raster_reproducible(self):
        strict, check = [], F.check

        def check_7pt(fig, min_pt=F.MIN_PT):  # the presets' own floor: 7 pt as printed
            strict.extend(d for d in check(fig, min_pt=S.MIN_PT) if " pt at the final size" in d)
            return check(fig, min_pt)
        F.check = check_7pt
        try:
            a = self.draw(os.path.join(TMP.name, "a"))
        finally:
            F.check = check
        self.assertEqual(S.DEFECTS, [])
        self.assertEqual(strict, [])
        self.assertEqual(len(a), 27)  # 13 figures of each scenario (8 two columns wide, 5 one), the sweep's
        for png in a:
            self.assertTrue(os.path.getsize(png[:-4] + ".pdf") > 0, png)
            self.assertGreaterEqual(png_dpi(png), 150, png)
        # three of them again (insets, a legend above, bars, the check's draws): the test stays short
        import plots as P
        out = os.path.join(TMP.name, "b")
        os.makedirs(out)
        fx = P.figure_context(os.path.join(self.cmp, "paper-sine"), "paper-sine", out, self.lst)
        b = [P.trajectory_figure(fx), P.time_figure(fx, "errors"), P.indices_figure(fx)]
        a = [os.path.join(TMP.name, "a", os.path.basename(p)) for p in b]
        for pa, pb in zip(a, b):
            for ext in (".png", ".pdf"):
                with open(pa[:-4] + ext, "rb") as fa, open(pb[:-4] + ext, "rb") as fb:
                    self.assertEqual(fa.read(), fb.read(), f"{os.path.basename(pa)[:-4]}{ext} differs between two draws")

    def test_readme_two_controller_example_clean(self):
        """The README's compare of two controllers: an onset inset of rounding noise (e_theta on the
        line, about 1e-10 rad) is left out rather than drawn as a block."""
        cmp2 = os.path.join(TMP.name, "cmp2")
        subprocess.run([WMR, "compare", os.path.join(ROOT, "configs/paper/line.yaml"), "--controllers",
                        "ahftsmc,hsmc", "--set", "time.duration=10", "--set", "time.log_period=0.02", "--out", cmp2],
                       check=True, capture_output=True)
        import plots as P
        out = os.path.join(TMP.name, "two")
        os.makedirs(out)
        del S.DEFECTS[:]
        self.assertEqual(len(P.scenario_figures(os.path.join(cmp2, "paper-line"), "paper-line", out, self.lst)), 13)
        self.assertEqual(S.DEFECTS, [])

    def test_ordinary_compares_draw_clean(self):
        """Two compares a user runs (the README's, at full length; line and sine for 8 s): once a
        panel's top tick label ran into the legend after the layout grew the panel, and an inset's
        two x tick labels into each other."""
        import plots as P
        for name, sets in (("full", []), ("eight", ["--set", "time.duration=8"])):
            d = os.path.join(TMP.name, f"ordinary-{name}")
            subprocess.run([WMR, "compare", os.path.join(ROOT, "configs/paper/line.yaml"),
                            os.path.join(ROOT, "configs/paper/sine.yaml"), "--controllers", "ahftsmc,hsmc", *sets,
                            "--quiet", "--out", d], check=True, capture_output=True)
            out = os.path.join(TMP.name, f"ordinary-{name}-figures")
            os.makedirs(out)
            del S.DEFECTS[:]
            for sc in ("paper-line", "paper-sine"):
                P.scenario_figures(os.path.join(d, sc), sc, out, self.lst)
            self.assertEqual(S.DEFECTS, [], name)

    def test_noise_inset_left_out(self):
        fig, ax = S.figure("one", 2.0)
        t = np.linspace(0, 10, 1001)
        y = np.where(t < 1, -0.5 * (1 - t), 0) + 1e-11 * np.sin(40 * t)
        ax.plot(t, y)
        self.assertTrue(S.is_noise(ax, [(t, y)], (4.5, 7)))
        self.assertIsNone(S.onset_inset(ax, [(t, y)], [{}], 5.0, 2.0))
        self.assertFalse(S.is_noise(ax, [(t, y + 1e-3 * (t > 5))], (4.5, 7)))
        self.assertIsNotNone(S.onset_inset(ax, [(t, y + 1e-3 * (t > 5))], [{}], 5.0, 2.0))

    def test_colours_from_wmr_list_and_distinct(self):
        styles = S.controller_styles(self.lst)
        self.assertEqual({c: s["color"] for c, s in styles.items()}, wmr_list.colours(self.lst))
        self.assertEqual(len({s["color"] for s in styles.values()}), len(styles))
        self.assertEqual(len({str(s["ls"]) for s in styles.values()}), len(styles))  # greyscale: dashes differ
        self.assertTrue(all(s["color"].upper() in S.OKABE_ITO for s in styles.values()))
        self.assertGreater(styles[L.REFERENCE]["lw"], max(s["lw"] for c, s in styles.items() if c != L.REFERENCE))


if __name__ == "__main__":
    unittest.main(verbosity=2)  # exit status 1 on any failure

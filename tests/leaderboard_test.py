#!/usr/bin/python3
"""The leaderboard page (tools/leaderboard.py through tools/report.py --page) on real runs: a tiny
compare of the paper's two scenarios (three controllers, both plants, one video), its page opened
in headless Chromium: the table sorts when a header is clicked, every link and source resolves, a
screenshot shows the page with its table. The committed results/index.html's links resolve too
(those into the runs folder, which tools/run.sh makes, are marked so).

    /usr/bin/python3 tests/leaderboard_test.py      (WMR_CLI: the wmr binary, default build/wmr)
"""
import html.parser
import json
import os
import shutil
import statistics
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CLI = os.environ.get("WMR_CLI", os.path.join(ROOT, "build", "wmr"))
CONTROLLERS = ("ahftsmc", "kanayama", "pid")

# appended to a copy of the page: clicks the "median" header twice, as a user would, and writes
# the controller column after each click into <body> attributes for --dump-dom to show
CLICKS = """<script>
(function(){
  var th = document.querySelector('#board th[data-key="median"]');
  function col(){ var t = document.getElementById('board'), i = th.cellIndex, out = [];
    for (var r = 0; r < t.tBodies[0].rows.length; r++) out.push(t.tBodies[0].rows[r].cells[i].getAttribute('data-v'));
    return out.join('|'); }
  document.body.setAttribute('data-before', col());
  th.click(); document.body.setAttribute('data-up', col()); document.body.setAttribute('data-up-sort', th.getAttribute('aria-sort'));
  th.click(); document.body.setAttribute('data-down', col()); document.body.setAttribute('data-down-sort', th.getAttribute('aria-sort'));
})();
</script>"""


class Links(html.parser.HTMLParser):
    """Every href and src of a page, with whether its element is marked data-local."""

    def __init__(self):
        super().__init__()
        self.links = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for k in ("href", "src"):
            if a.get(k):
                self.links.append((tag, a[k], "data-local" in a))


def links_of(path):
    p = Links()
    with open(path, encoding="utf-8") as f:
        p.feed(f.read())
    return p.links


def chromium(*args):
    exe = shutil.which("chromium")
    if not exe:
        raise AssertionError("chromium is not installed (tools/setup.sh --tests installs it)")
    return subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", *args],
                          capture_output=True, text=True, timeout=120)


class Page(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="wmr-page-")
        cls.site = os.path.join(cls.tmp, "site")
        cls.cmp = os.path.join(cls.site, "runs", "paper")
        scen = [os.path.join(ROOT, "configs", "paper", f) for f in ("line.yaml", "sine.yaml")]
        subprocess.run([CLI, "compare", *scen, "--controllers", ",".join(CONTROLLERS), "--plants", "analytic,mujoco",
                        "--set", "time.duration=6", "--video-for", "ahftsmc", "--out", cls.cmp, "-q"], check=True)
        cls.page = os.path.join(cls.site, "index.html")
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "report.py"), cls.cmp, "--wmr", CLI,
                        "--out", os.path.join(cls.site, "README.md"), "--suite", cls.cmp, "--page", cls.page],
                       check=True, capture_output=True)
        cls.profile = os.path.join(cls.tmp, "profile")  # chromium's own files stay in the scratch folder

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_every_link_and_source_resolves(self):
        links = links_of(self.page)
        self.assertTrue(any(t == "video" for t, _, _ in links), "the video the compare made is on the page")
        self.assertTrue(any(t == "a" and h == "README.md" for t, h, _ in links), "the page links its report")
        for tag, h, _ in links:
            if h.startswith("#"):
                continue
            self.assertTrue(os.path.exists(os.path.join(self.site, h.split("#")[0])), f"<{tag}> {h} does not resolve")

    def test_the_table_holds_the_runs_medians(self):
        with open(self.page, encoding="utf-8") as f:
            text = f.read()
        rows = text.split('<table id="board"', 1)[1].split("</table>", 1)[0].split("<tr data-field")[1:]
        self.assertEqual(len(rows), len(CONTROLLERS) * 2)  # one field, both plants
        for c in CONTROLLERS:
            vals = []
            for sc in ("paper-line", "paper-sine"):
                with open(os.path.join(self.cmp, sc, "mujoco", c, "metrics.json")) as f:
                    m = json.load(f)
                if m["complete"]:
                    vals.append(m["primary"]["value"])
            row = next(r for r in rows if f">{c}</td>" in r and ">mujoco</td>" in r)
            median = row.split('<td data-v="', 5)[5].split('"', 1)[0]  # suite, plant, controller, rank, median
            self.assertEqual(float(median), statistics.median(vals))

    def test_the_table_sorts_when_a_header_is_clicked(self):
        probe = os.path.join(self.site, "probe.html")
        with open(self.page, encoding="utf-8") as f:
            text = f.read()
        with open(probe, "w", encoding="utf-8") as f:
            f.write(text.replace("</body>", CLICKS + "</body>"))
        r = chromium(f"--user-data-dir={self.profile}", "--dump-dom", "file://" + probe)
        self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        body = r.stdout.split("<body", 1)[1].split(">", 1)[0]
        attrs = dict(p.split('="', 1) for p in (x.strip() for x in body.split('" ')) if '="' in p)
        attrs = {k.strip(): v.rstrip('"') for k, v in attrs.items()}
        num = lambda s: [float(x) for x in s.split("|") if x]
        up, down = num(attrs["data-up"]), num(attrs["data-down"])
        self.assertEqual(len(up), len(CONTROLLERS) * 2)
        self.assertEqual(up, sorted(up))
        self.assertEqual(down, sorted(down, reverse=True))
        self.assertNotEqual(num(attrs["data-before"]), up)  # the page opens ranked, not by the median
        self.assertEqual((attrs["data-up-sort"], attrs["data-down-sort"]), ("ascending", "descending"))

    def test_a_screenshot_shows_the_page_and_its_table(self):
        import matplotlib.image
        import numpy as np
        shot = os.path.join(self.tmp, "shot.png")
        r = chromium(f"--user-data-dir={self.profile}", "--window-size=1280,900", f"--screenshot={shot}",
                     "file://" + self.page)
        self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        img = (matplotlib.image.imread(shot)[..., :3] * 255).round().astype(int)
        self.assertEqual(img.shape[:2], (900, 1280))
        dark = (img.sum(axis=2) < 200).mean()  # text
        self.assertGreater(dark, 0.005, "the screenshot is blank")
        header = (np.abs(img - np.array([0xdd, 0xe6, 0xf0])).sum(axis=2) <= 6).mean()  # the table's header colour
        self.assertGreater(header, 0.005, "the leaderboard's table is not in the first screen")


class CommittedPage(unittest.TestCase):
    def test_its_links_resolve_but_those_into_the_runs_tools_run_sh_makes(self):
        page = os.path.join(ROOT, "results", "index.html")
        links = links_of(page)
        self.assertTrue(links)
        for tag, h, local in links:
            if h.startswith("#"):
                continue
            if local:
                self.assertTrue(h.startswith("runs/"), f"<{tag}> {h} is marked local but is not in the runs folder")
                continue
            self.assertTrue(os.path.exists(os.path.join(ROOT, "results", h.split("#")[0])), f"<{tag}> {h} does not resolve")


if __name__ == "__main__":
    unittest.main()

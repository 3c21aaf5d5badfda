"""Render a report in headless Chromium (Debian's ``chromium``) and read what it shows.

A copy of the page gets a script that, once every image has loaded, draws each figure onto a
canvas and counts its distinct colours; ``--dump-dom`` returns the page with that count in
it. A figure that failed to decode has no size, and a blank one has a single colour.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import tempfile
from pathlib import Path

PROBE = """<script>
window.addEventListener('load', function () {
  var found = [];
  document.querySelectorAll('img').forEach(function (img, index) {
    var canvas = document.createElement('canvas');
    canvas.width = img.naturalWidth; canvas.height = img.naturalHeight;
    var colours = 0;
    if (img.naturalWidth > 0) {
      var context = canvas.getContext('2d');
      context.drawImage(img, 0, 0);
      var data = context.getImageData(0, 0, canvas.width, canvas.height).data;
      var seen = {};
      for (var i = 0; i < data.length; i += 4 * 7) {
        seen[(data[i] << 16) | (data[i + 1] << 8) | data[i + 2]] = 1;
      }
      colours = Object.keys(seen).length;
    }
    var heading = img.previousElementSibling;
    found.push({index: index, title: heading ? heading.textContent : '',
                width: img.naturalWidth, height: img.naturalHeight, colours: colours,
                shown_width: img.getBoundingClientRect().width});
  });
  var out = document.createElement('pre');
  out.id = 'figure-check';
  out.textContent = JSON.stringify(found);
  document.body.appendChild(out);
});
</script>"""

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1200,2000"]


def chromium() -> str | None:
    """The Chromium executable, or None when it is not installed."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def rendered_figures(page: Path) -> list[dict]:
    """Each figure of ``page`` as Chromium shows it: title, pixel size, distinct colours."""
    with tempfile.TemporaryDirectory() as folder:
        copy = Path(folder) / "page.html"
        copy.write_text(page.read_text(encoding="utf-8").replace("</body>", PROBE + "</body>"),
                        encoding="utf-8")
        done = subprocess.run([chromium(), *FLAGS, f"--user-data-dir={folder}/profile",
                               "--virtual-time-budget=10000", "--dump-dom", copy.as_uri()],
                              capture_output=True, text=True, timeout=90, check=True)
    dom = done.stdout
    start = dom.index('<pre id="figure-check">') + len('<pre id="figure-check">')
    return json.loads(dom[start:dom.index("</pre>", start)].replace("&quot;", '"'))


def screenshot(page: Path, png: Path) -> Path:
    """A screenshot of ``page`` (for a person to look at)."""
    with tempfile.TemporaryDirectory() as folder:
        subprocess.run([chromium(), *FLAGS, f"--user-data-dir={folder}/profile",
                        f"--screenshot={png}", page.as_uri()], capture_output=True, timeout=90,
                       check=True)
    return png

"""print_markers: every code of a map on paper at its true size, decodable, and the layout plan."""
import io
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from pyzbar import pyzbar

from dron_path.world.floor_print import MM_PER_INCH, PAPER_MM, code_figure, sheets, smallest_paper, wall_offsets
from dron_path.world.maps import load_map

ROOT = Path(__file__).resolve().parents[1]
SMALL = """height: 3.0
rows: 10
spacing: 0.5
walls:
  - {from: [0, 0], to: [3, 0]}
  - {from: [3, 0], to: [3, 2]}
  - {from: [3, 2], to: [0, 2]}
  - {from: [0, 2], to: [0, 0]}
qr_markers:
  - {position: [0.5, 0.5], size: 0.15}
  - {position: [2.0, 1.2], size: 0.15}
"""


def render(figure, dpi=150):
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi)
    return np.asarray(Image.open(io.BytesIO(buffer.getvalue())).convert("L"))


def test_each_page_decodes_and_the_code_has_its_printed_size(tmp_path):
    (tmp_path / "small.yaml").write_text(SMALL)
    room = load_map(tmp_path / "small.yaml")
    pages = sheets(room.qr_markers, "A4")
    assert len(pages) == 2  # 150 mm fits an A4 page whole
    for sheet in pages:
        marker = room.qr_markers[sheet.index]
        pixels = render(code_figure(marker, sheet, "A4", sheet.index + 1))
        expected = np.array(PAPER_MM["A4"][::-1]) / MM_PER_INCH * 150  # the page at 150 dpi, to a pixel
        assert np.all(np.abs(np.array(pixels.shape) - expected) <= 1)
        decoded = pyzbar.decode(pixels)
        assert [code.data.decode() for code in decoded] == [marker.payload]
        # the dark modules span the symbol: 21 of the code's 25 modules (a 2-module quiet zone each side)
        code_rows = slice(0, int((12.0 + 150.0 + 1.0) / MM_PER_INCH * 150))  # above the caption
        dark = np.argwhere(pixels[code_rows] < 128)
        span_mm = (dark[:, 1].max() - dark[:, 1].min() + 1) / 150 * MM_PER_INCH
        assert span_mm == pytest.approx(150 * 21 / 25, abs=1.0)


def test_a_code_too_large_for_the_paper_is_tiled_or_its_paper_named():
    square = load_map("square")  # 0.3 m codes
    pages = sheets(square.qr_markers[:1], "A4")
    assert len(pages) == 4 and {page.tiles for page in pages} == {(2, 2)}
    assert smallest_paper(300.0) == "A2"
    assert sheets(square.qr_markers[:1], "A2")[0].tiles == (1, 1)


def test_the_plan_offsets_are_the_maps_positions():
    square = load_map("square")
    marker = square.qr_markers[0]
    (d0, _), (d1, _) = wall_offsets(marker.position, square.walls)
    assert sorted([d0, d1]) == pytest.approx(sorted([marker.position[0], marker.position[1]]))


def test_the_command_writes_the_pdf_and_the_plan(tmp_path):
    (tmp_path / "small.yaml").write_text(SMALL)
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "print_markers"), "--map", str(tmp_path / "small.yaml"),
                           "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "2 codes of map small on 2 A4 pages" in done.stdout
    pdf = (tmp_path / "out" / "markers.pdf").read_bytes()
    assert pdf.startswith(b"%PDF") and pdf.count(b"/Type /Page\n") + pdf.count(b"/Type /Page ") >= 2
    assert (tmp_path / "out" / "plan.png").stat().st_size > 10_000 and (tmp_path / "out" / "plan.pdf").exists()
    bad = subprocess.run([sys.executable, str(ROOT / "scripts" / "print_markers"), "--map", "/no/map.yaml",
                          "--out", str(tmp_path / "x")], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 1 and "/no/map.yaml" in bad.stderr and "Traceback" not in bad.stderr

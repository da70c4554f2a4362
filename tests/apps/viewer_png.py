"""What viewer_test.sh's checks share: a screenshot with its record (PNG.json), the projection of
docs/viewer.md worked from the record's parameters (not taken from the viewer), and a colour match."""
import json

import matplotlib.image as mpimg


def load(png):
    """The screenshot as integer RGB rows, and its record."""
    img = (mpimg.imread(png)[:, :, :3] * 255).round().astype(int)
    with open(png + ".json") as f:
        return img, json.load(f)


def projector(meta):
    """pixel(x, y): the pixel (column, row) of the floor point (x, y) m."""
    p = meta["projection"]
    rx, ry, rw, rh = p["region_px"]

    def pixel(x, y):
        return (int(round(rx + rw / 2 + (x - p["centre_m"][0]) * p["pixels_per_m"])),
                int(round(ry + rh / 2 - (y - p["centre_m"][1]) * p["pixels_per_m"])))
    return pixel


def near(colour, want, tolerance=8):
    return all(abs(int(a) - int(b)) <= tolerance for a, b in zip(colour, want))

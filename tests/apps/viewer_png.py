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


def members_where(png, names, starts):
    """The screenshot of robots watched on the bus: its members are names, in order, each in a
    colour of its own, shown over five ticks, within 1 cm of its start (x, y) and drawn there in its
    colour. Returns the image, its record and its projector."""
    img, m = load(png)
    pixel = projector(m)
    ms = m["members"]
    assert [x["name"] for x in ms] == names, ms
    assert len({tuple(x["colour"]) for x in ms}) == len(ms), ms
    for x, at in zip(ms, starts):
        assert x["ticks"] > 5, x
        assert abs(x["pose"][0] - at[0]) < 0.01 and abs(x["pose"][1] - at[1]) < 0.01, x
        px, py = pixel(x["pose"][0], x["pose"][1])
        assert near(img[py, px], x["colour"]), f"{x['name']} at {px},{py} is {list(img[py, px])}, its colour {x['colour']}"
    print(png, [(x["name"], x["ticks"]) for x in ms])
    return img, m, pixel

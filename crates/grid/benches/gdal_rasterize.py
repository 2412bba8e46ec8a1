"""Times GDAL's rasteriser on the dangers the grid benchmark wrote, plus the paper's weights.

Arguments: one `size:width:height:file.json` per grid size; each file is a JSON list of
GeoJSON geometries in grid coordinates (column, row), so the identity transform applies.
Prints one line per size: size, cells, best time of 5 in seconds (rasterize with
all_touched=True, then the 8-neighbour count and the weights in NumPy), and GDAL's blocked
share.
"""

import json
import sys
import time

import numpy as np
import rasterio.features
from affine import Affine


def weights(mask: np.ndarray) -> np.ndarray:
    padded = np.pad(mask, 1, constant_values=1).astype(np.uint8)
    h, w = mask.shape
    n = np.zeros((h, w), dtype=np.uint8)
    for dr in (0, 1, 2):
        for dc in (0, 1, 2):
            if (dr, dc) != (1, 1):
                n += padded[dr : dr + h, dc : dc + w]
    wts = np.where(n == 0, 1.0, 1.0 + 0.5 * np.exp2(n.astype(np.float32) - 1.0)).astype(np.float32)
    wts[mask.astype(bool)] = np.inf
    return wts


def main() -> None:
    for arg in sys.argv[1:]:
        size, width, height, path = arg.split(":", 3)
        width, height = int(width), int(height)
        with open(path) as f:
            geoms = json.load(f)
        best = float("inf")
        mask = None
        for _ in range(5):
            t = time.perf_counter()
            mask = rasterio.features.rasterize(
                ((g, 1) for g in geoms),
                out_shape=(height, width),
                transform=Affine.identity(),
                all_touched=True,
                fill=0,
                dtype="uint8",
            )
            weights(mask)
            best = min(best, time.perf_counter() - t)
        print(f"{size} {width * height} {best:.6f} GDAL-blocked-share {mask.mean():.4f}")


if __name__ == "__main__":
    main()

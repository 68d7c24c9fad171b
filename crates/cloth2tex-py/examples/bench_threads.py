"""Prints the wall time of two fits in a row and of two fits in two
threads (the GIL is released while fitting), twice.

Usage: python bench_threads.py INPUTS [STEPS]
(INPUTS: a folder with front.png, back.png and their landmark files, as
`cloth2tex fit --example tshirt --out OUT` writes into OUT/inputs.)
"""

from __future__ import annotations

import sys
import threading
import time
from pathlib import Path

import cloth2tex


def main(inputs: Path, steps: int = 80) -> None:
    def one() -> None:
        cloth2tex.fit(
            inputs / "front.png", inputs / "back.png", "tshirt",
            front_landmarks=inputs / "front_landmarks.json", back_landmarks=inputs / "back_landmarks.json", steps=steps,
        )

    one()  # loads the inpainting model
    for _ in range(2):
        start = time.perf_counter()
        one()
        one()
        in_a_row = time.perf_counter() - start
        threads = [threading.Thread(target=one) for _ in range(2)]
        start = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        print(f"two fits in a row {in_a_row:.2f} s, in two threads {time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main(Path(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 80)

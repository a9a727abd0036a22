"""A short demo of chapter 3: python -m mrkit.demo."""

from __future__ import annotations

import numpy as np

import mrkit


def main() -> None:
    np.set_printoptions(precision=4, suppress=True)
    R = mrkit.so3.exp([0.0, 0.0, np.pi])
    print("R = exp([0, 0, pi]):\n", R)
    print("log(R) =", mrkit.so3.log(R))
    V = np.array([0.0, 1.0, 1.0, 3.0, 10.0, 10.0]) * np.pi / (2 * np.sqrt(2))
    print("T = exp([S theta]) of exercise 3.4(d):\n", mrkit.se3.exp(V))


if __name__ == "__main__":
    main()

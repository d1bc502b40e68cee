"""Do identities and zero vectors in a batch slow rot3d down?

Run from the repository root::

    python benchmarks/special_rows.py     # -> benchmarks/results/special_rows.md

Real data holds identity rotations: zero rotation vectors and angular velocities,
``[1, 0, 0, 0]`` quaternions, identity matrices. A kernel that leaves such rows to its
general code, or a whole-array path that rescales every row because some have a zero
norm, runs several times slower on them. For each operation this times, paired in
rounds, a batch of 10^4 random rotations and the same batch with every fifth row
replaced by the identity; the ratio is the second time over the first (1: no
slowdown). Nothing here asserts anything.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
import timeit
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

# run.py re-executes the process without OpenBLAS overrides (as for the main
# benchmark) and names the processor.
import run as bench  # noqa: E402

import rot3d

N = 10**4
ROUNDS = 7
RESULTS = Path(__file__).resolve().parent / "results" / "special_rows.md"


def _cases() -> dict:
    rng = np.random.default_rng(0)
    q = rot3d.random_quaternions(N, rng)
    q_id = q.copy()
    q_id[::5] = [1.0, 0.0, 0.0, 0.0]
    v = rng.standard_normal((N, 3))
    v_id = v.copy()
    v_id[::5] = 0.0
    R, R_id = rot3d.quaternion_to_matrix(q), rot3d.quaternion_to_matrix(q_id)
    e = rng.uniform(-3, 3, (N, 3))
    e_id = e.copy()
    e_id[::5] = 0.0
    other = q[::-1].copy()
    xyz = {"extrinsic": True}
    return {
        "rotvec_to_quaternion": (rot3d.rotvec_to_quaternion, v, v_id),
        "rotvec_to_matrix": (rot3d.rotvec_to_matrix, v, v_id),
        "quaternion_exp": (rot3d.quaternion_exp, v, v_id),
        "quaternion_to_rotvec": (rot3d.quaternion_to_rotvec, q, q_id),
        "quaternion_log": (rot3d.quaternion_log, q, q_id),
        "quaternion_to_axis_angle": (rot3d.quaternion_to_axis_angle, q, q_id),
        "quaternion_to_matrix": (rot3d.quaternion_to_matrix, q, q_id),
        "matrix_to_quaternion": (rot3d.matrix_to_quaternion, R, R_id),
        "matrix_to_rotvec": (rot3d.matrix_to_rotvec, R, R_id),
        "matrix_to_axis_angle": (rot3d.matrix_to_axis_angle, R, R_id),
        "euler_to_quaternion": (lambda a: rot3d.euler_to_quaternion(a, "xyz", **xyz), e, e_id),
        "euler_to_matrix": (lambda a: rot3d.euler_to_matrix(a, "xyz", **xyz), e, e_id),
        "quaternion_to_euler": (lambda a: rot3d.quaternion_to_euler(a, "xyz", **xyz), q, q_id),
        "matrix_to_euler": (lambda a: rot3d.matrix_to_euler(a, "xyz", **xyz), R, R_id),
        "quaternion_multiply": (lambda a: rot3d.quaternion_multiply(a, other), q, q_id),
        "quaternion_rotate": (lambda a: rot3d.quaternion_rotate(a, v), q, q_id),
        "quaternion_distance": (lambda a: rot3d.quaternion_distance(a, other), q, q_id),
        "slerp": (lambda a: rot3d.slerp(a, other, 0.3), q, q_id),
        "quaternion_canonical": (rot3d.quaternion_canonical, q, q_id),
        "quaternion_normalize": (rot3d.quaternion_normalize, q, q_id),
    }


def main() -> None:
    warnings.simplefilter("ignore")  # gimbal lock does not occur at the identity
    lines = [
        "# Identity rows in a batch",
        "",
        f"Measured {time.strftime('%Y-%m-%dT%H:%M:%S')} on {bench._cpu_name()} "
        f"({os.cpu_count()} cores), numpy {np.__version__}; load average before "
        "{:.2f}, {:.2f}, {:.2f}. Command: python benchmarks/special_rows.py. ".format(
            *os.getloadavg())
        + "N = 10^4; 'with identities': every fifth row the "
        f"identity. Medians of {ROUNDS} paired rounds.",
        "",
        "| operation | random | with identities | ratio |",
        "|---|---|---|---|",
    ]
    for name, (fn, plain, special) in _cases().items():
        times: dict = {"plain": [], "special": []}
        for _ in range(ROUNDS):
            for key, x in (("plain", plain), ("special", special)):
                times[key].append(timeit.timeit(lambda f=fn, x=x: f(x), number=20) / 20 * 1e6)
        ratio = statistics.median(b / a for a, b in zip(times["plain"], times["special"],
                                                        strict=True))
        lines.append(f"| {name} | {statistics.median(times['plain']):.0f} us | "
                     f"{statistics.median(times['special']):.0f} us | {ratio:.2f} |")
        print(lines[-1], flush=True)
    RESULTS.write_text("\n".join(lines) + "\n")
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()

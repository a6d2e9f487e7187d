#!/usr/bin/env python3
"""Reference real modes by scipy.sparse.linalg.eigsh in shift-invert mode.

Reads K and M (Matrix Market, as written by corrugation::eigen::matrix_market, e.g. by
`cargo run --release --example bench_real_modes`), and solves K phi = lambda M phi for the
`--modes` eigenvalues nearest the shift `--sigma` with

    scipy.sparse.linalg.eigsh(K, k=modes, M=M, sigma=sigma, which='LM', tol=tol)

i.e. ARPACK's implicitly restarted Lanczos on (K - sigma M)^-1 M, with the factorisation of
K - sigma M by SuperLU (scipy's splu, its default COLAMD ordering) done inside eigsh. With a
small negative sigma (the bench passes our Lanczos's first shift, -0.01 omega_max^2) the
nearest eigenvalues are the lowest ones, rigid-body modes included.

The timed wall clock covers the eigsh call only (matrix reading excluded). `--split-factor`
additionally times one splu of K - sigma M exactly as eigsh forms it, in a separate run before
eigsh (it is not subtracted from anything; it says how much of eigsh's time is SuperLU).

Residuals are computed as in corrugation (src/eigen/real_modes.rs): every mode is
M-normalised and r = ||K phi - lambda M phi|| / max(||K phi||, max(|lambda|, |sigma|) ||M phi||).

Prints one JSON line: seconds, modes, worst_residual, peak_rss_mib (ru_maxrss of this
process), splu_seconds (or null), lowest/highest eigenvalue, tol, ncv; `--eigenvalues-out FILE`
writes the sorted eigenvalues, one per line.

Requires numpy and scipy (exit code 3 with a message if they are missing).
"""

import argparse
import json
import resource
import sys
import time


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("stiffness", help="K.mtx")
    parser.add_argument("mass", help="M.mtx")
    parser.add_argument("--modes", type=int, required=True, help="number of modes k")
    parser.add_argument("--sigma", type=float, required=True, help="shift (rad^2/s^2)")
    parser.add_argument(
        "--tol",
        type=float,
        default=1e-11,
        help="ARPACK relative accuracy of the Ritz values (default 1e-11, the same Ritz test as "
        "corrugation's ritz_tolerance; 0 = machine precision)",
    )
    parser.add_argument("--ncv", type=int, default=None, help="Lanczos vectors (default: scipy's, max(2k+1, 20))")
    parser.add_argument("--split-factor", action="store_true", help="also time one splu of K - sigma M")
    parser.add_argument("--eigenvalues-out", default=None, help="write the sorted eigenvalues here")
    args = parser.parse_args()

    try:
        import numpy as np
        import scipy
        import scipy.io
        import scipy.sparse
        import scipy.sparse.linalg
    except ImportError as e:
        print(
            f"eigsh_ref.py needs numpy and scipy ({e}); e.g. python3 -m venv target/scipy-venv && "
            "target/scipy-venv/bin/pip install scipy",
            file=sys.stderr,
        )
        sys.exit(3)

    K = scipy.sparse.csc_matrix(scipy.io.mmread(args.stiffness))
    M = scipy.sparse.csc_matrix(scipy.io.mmread(args.mass))
    n = K.shape[0]
    if K.shape != M.shape or K.shape[0] != K.shape[1]:
        sys.exit(f"K {K.shape} and M {M.shape} must be square and of one size")
    if not 0 < args.modes < n:
        sys.exit(f"--modes must be in 1..{n - 1}, got {args.modes}")

    splu_seconds = None
    if args.split_factor:
        t = time.perf_counter()
        op = (K - args.sigma * M).tocsc()
        lu = scipy.sparse.linalg.splu(op)
        splu_seconds = time.perf_counter() - t
        factor_nonzeros = int(lu.L.nnz + lu.U.nnz)
        del lu, op
    else:
        factor_nonzeros = None

    t = time.perf_counter()
    values, vectors = scipy.sparse.linalg.eigsh(
        K, k=args.modes, M=M, sigma=args.sigma, which="LM", tol=args.tol, ncv=args.ncv
    )
    seconds = time.perf_counter() - t

    order = np.argsort(values)
    values = values[order]
    vectors = vectors[:, order]
    # M-normalise, then the same relative residual as corrugation.
    mv = M @ vectors
    scale = 1.0 / np.sqrt(np.einsum("ij,ij->j", vectors, mv))
    vectors = vectors * scale
    mv = mv * scale
    kv = K @ vectors
    r = np.linalg.norm(kv - mv * values, axis=0)
    reference = np.maximum(
        np.linalg.norm(kv, axis=0),
        np.maximum(np.abs(values), abs(args.sigma)) * np.linalg.norm(mv, axis=0),
    )
    residuals = np.where(reference > 0, r / np.where(reference > 0, reference, 1.0), 0.0)

    if args.eigenvalues_out:
        with open(args.eigenvalues_out, "w") as f:
            for v in values:
                f.write(f"{v:.17e}\n")

    peak_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    ncv = args.ncv if args.ncv is not None else min(n, max(2 * args.modes + 1, 20))
    print(
        json.dumps(
            {
                "seconds": seconds,
                "modes": int(len(values)),
                "worst_residual": float(residuals.max()),
                "peak_rss_mib": peak_kib / 1024.0,
                "splu_seconds": splu_seconds,
                "splu_factor_nonzeros": factor_nonzeros,
                "lowest_eigenvalue": float(values[0]),
                "highest_eigenvalue": float(values[-1]),
                "dof": int(n),
                "tol": args.tol,
                "ncv": int(ncv),
                "scipy": scipy.__version__,
            }
        )
    )


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Ideal code lengths of a mask under tile-local contexts: what tiles of the lossless mask codec
cost before any coder runs.

    bench/mask_tile_context.py RAW.h5 "o1;o2;..." [TILE]

RAW.h5 is a raw space (`cspz sample`), the offsets (each "d0,d1,...", causal) the template to
condition on, TILE the tile edge (default 4). Prints, in bytes, the summed adaptive
Krichevsky-Trofimov code length of every voxel given its context (each context's sequential
code length from its final counts; a coder with ideal learning per context, no mixing) for:
the whole grid; tiles of TILE^n coded alone, a neighbour known when it is in the same tile or in
a uniform tile (ternary: 0, 1, unknown); a 2x coarse level (free, forbidden, mixed per 2^n cell)
coded whole; and the fine voxels of mixed cells only, in tiles, a neighbour known when it is in
the same tile or in a uniform cell, alone and with counts of the outward coarse neighbours.
Needs numpy, scipy and h5py (python3-numpy, python3-scipy, python3-h5py). BENCHMARKS.md, "Mask
codec", "Contexts for a random-access mask".
"""
import h5py, numpy as np, sys, math
from scipy.special import gammaln
M = h5py.File(sys.argv[1])['forbidden'][...].astype(np.uint8)
n = M.ndim; S = M.shape
print("shape", S, "forbidden", M.mean())

def kt_bits(ctx, bit):
    # adaptive KT code length (binary) summed over contexts
    key = ctx.astype(np.int64) * 2 + bit
    cnt = np.bincount(key, minlength=2 * (int(ctx.max()) + 1)).reshape(-1, 2)
    n0, n1 = cnt[:, 0].astype(float), cnt[:, 1].astype(float)
    used = (n0 + n1) > 0
    L = -(gammaln(n0 + .5) + gammaln(n1 + .5) - gammaln(n0 + n1 + 1) - math.log(math.pi)) / math.log(2)
    return L[used].sum(), used.sum()

def shift(A, o, fill):
    # B[v] = A[v+o], fill outside
    B = np.full(A.shape, fill, dtype=A.dtype)
    src = tuple(slice(max(0, k), A.shape[a] - max(0, -k)) for a, k in enumerate(o))
    dst = tuple(slice(max(0, -k), A.shape[a] - max(0, k)) for a, k in enumerate(o))
    B[dst] = A[src]
    return B

def unit(a, s=-1):
    o = [0] * n; o[a] = s; return tuple(o)
tmpl = [tuple(map(int, t.split(','))) for t in sys.argv[2].split(';')] if len(sys.argv) > 2 else None
if tmpl is None:
    tmpl = [unit(a) for a in range(n)]
    for a in range(n - 1):
        o = [0] * n; o[a] = -1; o[a + 1] = 1; tmpl.append(tuple(o))
K = len(tmpl)
print("template", tmpl)

# whole-grid context (missing -> 0, simple)
ctx = np.zeros(S, np.int64)
for k, o in enumerate(tmpl):
    ctx |= shift(M, o, 0).astype(np.int64) << k
b, u = kt_bits(ctx.ravel(), M.ravel())
print(f"whole grid, {K} offsets: {b/8:.0f} bytes, contexts {u}")

T = int(sys.argv[3]) if len(sys.argv) > 3 else 4
idx = np.indices(S)
tile_id = np.zeros(S, np.int64)
for a in range(n):
    tile_id = tile_id * ((S[a] + T - 1) // T) + idx[a] // T
# tile classes
tsum = np.bincount(tile_id.ravel(), weights=M.ravel().astype(float))
tcnt = np.bincount(tile_id.ravel())
tcls = np.where(tsum == 0, 0, np.where(tsum == tcnt, 1, 2))
mixed_t = tcls[tile_id] == 2
print("tiles", len(tcls), "mixed", (tcls == 2).sum(), "voxels in mixed tiles", mixed_t.sum())

def ternary_ctx(known_fn):
    c = np.zeros(S, np.int64)
    for k, o in enumerate(tmpl):
        v = shift(M, o, 0).astype(np.int64)
        kn = known_fn(o)
        c = c * 3 + np.where(kn, v, 2)
    return c

# A neighbour is known when it lies in the voxel's own tile (causal by the template) or in a
# uniform region (class 0 or 1) of the partition `region_id` with classes `region_cls`.
def known_in(region_id, region_cls):
    def known(o):
        same = shift(tile_id, o, -1) == tile_id
        nr = shift(region_id, o, -1)
        ncls = np.where(nr >= 0, region_cls[np.maximum(nr, 0)], 3)
        return same | (ncls < 2)
    return known
# tile-local: the regions are the tiles themselves
c = ternary_ctx(known_in(tile_id, tcls))
b, u = kt_bits(c[mixed_t], M[mixed_t])
print(f"tile-local {T}^n, ternary: {b/8:.0f} bytes, contexts {u}")

# coarse 2x level
C2 = 2
cid = np.zeros(S, np.int64); CS = tuple((s + C2 - 1) // C2 for s in S)
for a in range(n):
    cid = cid * CS[a] + idx[a] // C2
csum = np.bincount(cid.ravel(), weights=M.ravel().astype(float)); ccnt = np.bincount(cid.ravel())
ccls = np.where(csum == 0, 0, np.where(csum == ccnt, 1, 2))
Cg = ccls.reshape(CS)
print("coarse cells", ccls.size, "mixed", (ccls == 2).sum(), "frac", (ccls == 2).mean())
mixed_c = ccls[cid] == 2
print("voxels in mixed cells", mixed_c.sum(), "per mixed tile", mixed_c.sum() / (tcls == 2).sum())
# coarse level cost: ternary symbol coded as two binary decisions with causal coarse context
cc = np.zeros(CS, np.int64)
for k, o in enumerate(tmpl):
    cc = cc * 3 + shift(Cg, o, 0)
# decision 1: mixed?  decision 2 (if not): forbidden?
isx = (Cg == 2).astype(np.uint8)
b1, u1 = kt_bits(cc.ravel(), isx.ravel())
nm = Cg != 2
b2, u2 = kt_bits(cc[nm], (Cg[nm] == 1).astype(np.uint8))
print(f"coarse level whole: {(b1+b2)/8:.0f} bytes, contexts {u1}+{u2}")
# fine voxels in mixed cells, tile-local, neighbour known if same tile or in a uniform coarse cell
c = ternary_ctx(known_in(cid, ccls))
b, u = kt_bits(c[mixed_c], M[mixed_c])
print(f"fine in mixed cells, tile {T}, ternary: {b/8:.0f} bytes, contexts {u}")
# plus parity-relative outward coarse neighbour classes (count of forbidden / free among 6)
nf = np.zeros(S, np.int64); nfr = np.zeros(S, np.int64)
for a in range(n):
    p = idx[a] % C2
    up = shift(Cg, unit(a, 1), 3)[tuple(idx[d] // C2 for d in range(n))]
    dn = shift(Cg, unit(a, -1), 3)[tuple(idx[d] // C2 for d in range(n))]
    out = np.where(p == 1, up, dn)
    nf += out == 1; nfr += out == 0
c2 = (c * 7 + nf) * 7 + nfr
b, u = kt_bits(c2[mixed_c], M[mixed_c])
print(f"  + outward coarse counts: {b/8:.0f} bytes, contexts {u}")

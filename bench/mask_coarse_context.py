#!/usr/bin/python3
"""Greedy context search for the fine voxels of a mask with a coarse level: which neighbours a
tile's coder should see once a 2x coarse level (free, forbidden, mixed per 2^n cell) is known
everywhere.

    bench/mask_coarse_context.py RAW.h5 [box|shear]

Codes (ideally) only the voxels of mixed cells, in tiles of 4^n (box: index-aligned; shear:
aligned with u_k = i_0 + ... + i_k, the absolute link angles of a serial chain). Candidate
features: every causal offset in {-1,0,1}^n with at most 3 non-zero entries and -2 along each
axis (ternary: 0, 1, or unknown when the neighbour lies in another tile's mixed cell), and per
axis the coarse class of the outward and inward neighbouring cell and the voxel's parity. Adds
the feature that minimises the summed adaptive Krichevsky-Trofimov code length, 16 times,
printing each step's total in bytes. Needs numpy, scipy and h5py. BENCHMARKS.md, "Mask codec",
"Contexts for a random-access mask".
"""
import h5py, numpy as np, sys, math
from scipy.special import gammaln
M = h5py.File(sys.argv[1])['forbidden'][...].astype(np.uint8)
n = M.ndim; S = M.shape
shear = len(sys.argv) > 2 and sys.argv[2] == 'shear'
T = 4
def kt_bits(ctx, bit):
    key = ctx.astype(np.int64) * 2 + bit
    cnt = np.bincount(key, minlength=2 * (int(key.max()) // 2 + 1)).reshape(-1, 2).astype(float)
    n0, n1 = cnt[:, 0], cnt[:, 1]
    L = -(gammaln(n0 + .5) + gammaln(n1 + .5) - gammaln(n0 + n1 + 1) - math.log(math.pi)) / math.log(2)
    return L.sum()
def shift(A, o, fill):
    B = np.full(A.shape, fill, dtype=A.dtype)
    src = tuple(slice(max(0, k), A.shape[a] - max(0, -k)) for a, k in enumerate(o))
    dst = tuple(slice(max(0, -k), A.shape[a] - max(0, k)) for a, k in enumerate(o))
    B[dst] = A[src]; return B
idx = np.indices(S)
u = np.cumsum(idx, axis=0) if shear else idx
tid = np.zeros(S, np.int64)
for a in range(n): tid = tid * (int(u[a].max()) // T + 1) + u[a] // T
_, tid = np.unique(tid.ravel(), return_inverse=True); tid = tid.reshape(S)
# coarse 2-cells (box, in i-space)
CS = tuple((s + 1) // 2 for s in S)
cid = np.zeros(S, np.int64)
for a in range(n): cid = cid * CS[a] + idx[a] // 2
csum = np.bincount(cid.ravel(), weights=M.ravel().astype(float)); ccnt = np.bincount(cid.ravel())
ccls = np.where(csum == 0, 0, np.where(csum == ccnt, 1, 2)).astype(np.int64)
mixed = ccls[cid] == 2
sel = mixed.ravel()
Mb = M.ravel()[sel]
print("coded voxels", sel.sum(), flush=True)
# candidate features, each a ternary (0,1,2=unknown) or 4-ary array over selected voxels
cands = {}
offs = set()
for o in np.ndindex(*([3] * n)):
    o = tuple(x - 1 for x in o)
    nz = [x for x in o if x != 0]
    if not nz or nz[0] >= 0 or len(nz) > 3: continue
    offs.add(o)
for a in range(n):
    o = [0] * n; o[a] = -2; offs.add(tuple(o))
print("fine candidates", len(offs), flush=True)
for o in offs:
    v = shift(M, o, 0).astype(np.int64)
    nt = shift(tid, o, -1); nc = shift(cid, o, -1)
    ncls = np.where(nc >= 0, ccls[np.maximum(nc, 0)], 3)
    kn = (nt == tid) | (ncls < 2)
    cands[('f',) + o] = np.where(kn, v, 2).ravel()[sel].astype(np.int8)
Cg = ccls.reshape(CS)
cidx = tuple(idx[d] // 2 for d in range(n))
for a in range(n):
    p = idx[a] % 2
    o1 = [0] * n; o1[a] = 1; o2 = [0] * n; o2[a] = -1
    up = shift(Cg, tuple(o1), 3)[cidx]; dn = shift(Cg, tuple(o2), 3)[cidx]
    cands[('c_out', a)] = np.where(p == 1, up, dn).ravel()[sel].astype(np.int8)
    cands[('c_in', a)] = np.where(p == 1, dn, up).ravel()[sel].astype(np.int8)
    cands[('par', a)] = p.ravel()[sel].astype(np.int8)
print("candidates", len(cands), flush=True)
ctx = np.zeros(sel.sum(), np.int64); chosen = []
base = kt_bits(ctx, Mb); print("empty", base / 8, flush=True)
for step in range(16):
    best = None
    for k, f in cands.items():
        if k in chosen: continue
        b = kt_bits(ctx * 4 + f, Mb)
        if best is None or b < best[0]: best = (b, k)
    chosen.append(best[1]); ctx = np.unique(ctx * 4 + cands[best[1]], return_inverse=True)[1].astype(np.int64)
    print(step, best[1], f"{best[0]/8:.0f} B", flush=True)

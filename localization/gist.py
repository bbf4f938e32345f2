"""GIST descriptor (Oliva & Torralba 2001), following the reference ``LMgist`` code.

The computation, for one image:

1. grey level = mean of the colour channels, resized to 256 x 256 (``cv2.INTER_AREA``),
   stretched to 0..255;
2. prefilter (``fc = 4``): ``log(1 + I)``, symmetric padding by 5 pixels, whitening by
   subtracting a Gaussian low-pass (``s1 = fc / sqrt(log 2)``) in the frequency domain,
   then local contrast normalisation ``I / (0.2 + sqrt(lowpass(I**2)))``;
3. symmetric padding by 32 pixels (320 x 320) and one FFT; the spectrum is multiplied by
   the 32 Gabor transfer functions of :func:`gabor_bank` (4 scales x 8 orientations) and
   transformed back;
4. the magnitude of each response, cropped back to 256 x 256, averaged over a 4 x 4 grid
   of 64 x 64 cells.

By default step 4 averages the magnitude over every d-th pixel only (d = 2, 4, 4, 8 for
scales 0-3, at the centres of d x d pixel groups), where the responses are computed
exactly at (320 / d)^2 size: about 4x faster, and within 1.2% (descriptor norm) of the
full computation on real frames (:func:`gist_descriptors`). ``exact=True`` averages
over every pixel, the reference.

Order of the 512 values: ``descriptor.reshape(4, 8, 4, 4)[scale, orientation, row, col]``
(C order). ``scale`` 0 is the finest (peak frequency 0.3 cycles/pixel, each next scale
1.85 times lower); ``orientation`` j has its pass band centred on the frequency direction
``-j * pi / 8`` (angle of ``(fx, fy)``, ``fy`` pointing down the image rows): j = 0
responds to vertical edges (horizontal intensity change); ``row``/``col`` index the grid
cell from the top-left of the image.
"""
from __future__ import annotations

import functools
import math
from concurrent.futures import ThreadPoolExecutor

import cv2
import numpy as np
import scipy.fft

from .threads import one_thread

IMAGE_SIZE = 256
N_SCALES = 4
N_ORIENTATIONS = 8
N_BLOCKS = 4
FC_PREFILTER = 4.0
BOUNDARY = 32
DESCRIPTOR_SIZE = N_SCALES * N_ORIENTATIONS * N_BLOCKS * N_BLOCKS  # 512

__all__ = ["gist_descriptor", "gist_descriptors", "gabor_bank", "DESCRIPTOR_SIZE"]


def gabor_bank(n: int, n_scales: int = N_SCALES, n_orientations: int = N_ORIENTATIONS) -> np.ndarray:
    """Gabor transfer functions of ``LMgist``'s ``createGabor``, in unshifted FFT layout.

    Parameters
    ----------
    n : int
        Side of the (square) padded image the filters apply to.

    Returns
    -------
    bank : ndarray of shape (n_scales * n_orientations, n, n), float32
        ``bank[s * n_orientations + j]`` is the filter of scale ``s`` and orientation ``j``:
        ``exp(-10 * 0.35 * (f / (n * f_s) - 1)**2 - 2 * o * pi * t_j**2)`` with ``f`` the
        radial frequency in bins, ``f_s = 0.3 / 1.85**s`` cycles/pixel,
        ``o = 16 * n_orientations**2 / 32**2``, and ``t_j`` the angle of ``(fx, fy)`` plus
        ``j * pi / n_orientations``, wrapped to ``[-pi, pi]``. Index ``[k, l]`` is the
        frequency ``(fy, fx) = (k, l)`` in numpy's FFT order (negative frequencies last).
    """
    if n < 2 or n % 2:
        raise ValueError(f"filter size must be an even number >= 2, got {n}")
    f = np.fft.fftfreq(n, 1.0 / n)  # bins: 0, 1, ..., n/2-1, -n/2, ..., -1
    fx, fy = np.meshgrid(f, f)
    radius = np.sqrt(fx**2 + fy**2)
    theta = np.arctan2(fy, fx)
    bank = np.empty((n_scales * n_orientations, n, n), dtype=np.float32)
    spread = 16.0 * n_orientations**2 / 32.0**2
    for s in range(n_scales):
        peak = 0.3 / 1.85**s
        radial = -10.0 * 0.35 * (radius / n / peak - 1.0) ** 2
        for j in range(n_orientations):
            t = theta + math.pi / n_orientations * j
            t = t + 2 * math.pi * (t < -math.pi) - 2 * math.pi * (t > math.pi)
            bank[s * n_orientations + j] = np.exp(radial - 2.0 * spread * math.pi * t**2)
    return bank


@functools.lru_cache(maxsize=4)
def _cached_bank(n: int) -> np.ndarray:
    bank = gabor_bank(n)
    bank.setflags(write=False)
    return bank


# The prefilter's Gaussian exp(-k**2 / s1**2) (s1**2 = 23.1 bins**2) is below 1e-11 beyond
# 24 bins: the low-pass keeps frequencies |kx|, |ky| <= 24 only, to far below float32
# rounding.
PREFILTER_BANDS = 24


@functools.lru_cache(maxsize=4)
def _prefilter_basis(n: int):
    """Real Fourier basis (n, 2K+1) and outer weights (float32) of the separable circular low-pass.

    The 2-D low-pass of the reference (FFT, multiply by ``exp(-(fx**2 + fy**2) / s1**2)``
    over the integer frequency bins, ``s1 = fc / sqrt(ln 2)``, inverse FFT) is
    ``C @ img @ C`` with ``C`` the circulant matrix of the 1-D Gaussian ``g_k = exp(-k**2 / s1**2)``;
    ``C = B diag(w) B.T`` with ``B`` the columns 1, cos(2 pi k x / n), sin(2 pi k x / n) for k = 1..K and ``w = (1, 2 g_k, 2 g_k) / n``.
    """
    s1 = FC_PREFILTER / math.sqrt(math.log(2.0))
    x = np.arange(n, dtype=np.float64)[:, None]
    k = np.arange(1, PREFILTER_BANDS + 1, dtype=np.float64)
    basis = np.concatenate([np.ones((n, 1)), np.cos(2 * np.pi * x * k / n), np.sin(2 * np.pi * x * k / n)], axis=1)
    gk = np.exp(-(k**2) / s1**2)
    w = np.concatenate([[1.0], 2 * gk, 2 * gk]) / n
    weights = np.outer(w, w).astype(np.float32)
    basis = basis.astype(np.float32)
    basis.setflags(write=False)
    weights.setflags(write=False)
    return basis, weights


def _lowpass(x: np.ndarray) -> np.ndarray:
    """The prefilter's Gaussian low-pass of (B, n, n) float32 (see :func:`_prefilter_basis`), by matmuls.

    ``B @ ((B.T @ x @ B) * weights) @ B.T`` per image, written as four 2-D products
    over the whole batch (each image's transposes folded in), so that BLAS gets a few
    large products instead of many small ones. The Gaussian passes the mean unchanged
    (``g_0 = 1``): it is taken out first, so that float32 rounds the variations only.
    """
    basis, weights = _prefilter_basis(x.shape[1])
    b, n, _ = x.shape
    k = basis.shape[1]
    mean = x.mean(axis=(1, 2), keepdims=True, dtype=np.float64).astype(np.float32)
    x = x - mean
    u = (x.reshape(b * n, n) @ basis).reshape(b, n, k)  # x B
    v = (u.transpose(0, 2, 1).reshape(b * k, n) @ basis).reshape(b, k, k)  # (B.T x B).T
    v *= weights  # symmetric weights: v = t.T, t = (B.T x B) * weights
    p = (v.reshape(b * k, k) @ basis.T).reshape(b, k, n)  # t.T B.T
    low = (p.transpose(0, 2, 1).reshape(b * n, k) @ basis.T).reshape(b, n, n)  # B t B.T
    low += mean
    return low


_MEAN_OF_RGB = np.full((1, 3), 1 / 3, np.float32)
_GREY_STRIP = 32


def grey_of(image: np.ndarray) -> np.ndarray:
    """The mean of R, G and B (the first three channels) as float32 (H, W).

    One OpenCV pass (numpy's ``astype(float32).mean(axis=2)`` over the short last axis
    took most of GIST's time on 960x540 frames), in strips of 32 rows so that each strip's
    float32 copy stays in cache: 1.5 -> 1.1 ms a 960x540 uint8 frame.
    """
    image = np.asarray(image)
    if image.ndim == 3 and image.shape[2] in (3, 4):
        grey = np.empty(image.shape[:2], dtype=np.float32)
        for top in range(0, len(image), _GREY_STRIP):
            strip = np.ascontiguousarray(image[top: top + _GREY_STRIP, :, :3], dtype=np.float32)
            cv2.transform(strip, _MEAN_OF_RGB, dst=grey[top: top + _GREY_STRIP])
        return grey
    if image.ndim == 2:
        return image.astype(np.float32)
    raise ValueError(f"image must have shape (H, W) or (H, W, 3|4), got {image.shape}")


def _to_grey(image: np.ndarray) -> np.ndarray:
    grey = grey_of(image)
    if grey.shape[0] < 2 or grey.shape[1] < 2:
        raise ValueError(f"image is too small for GIST: {grey.shape}")
    if grey.shape != (IMAGE_SIZE, IMAGE_SIZE):
        grey = _resize(grey)
    # A NaN or an infinity survives the area averages, so the 256 x 256 extremes, needed
    # anyway, tell whether the image had one (checking the full frame cost 0.2-0.3 ms).
    low, high = grey.min(), grey.max()
    if not np.isfinite(high - low):
        raise ValueError("image contains non-finite values")
    grey = grey - low
    if high > low:
        grey = grey * (255.0 / (high - low))
    return grey


def _resize(grey: np.ndarray) -> np.ndarray:
    """``cv2.resize(grey, (256, 256), interpolation=cv2.INTER_AREA)`` of float32 (H, W).

    Shrinking (where INTER_AREA averages areas): two sparse products, rows then columns,
    within 5e-5 (of 255) of OpenCV's result and 1.25x faster on 960x540 frames. OpenCV
    otherwise (it interpolates bilinearly where an axis grows).
    """
    h, w = grey.shape
    if h < IMAGE_SIZE or w < IMAGE_SIZE:
        return cv2.resize(grey, (IMAGE_SIZE, IMAGE_SIZE), interpolation=cv2.INTER_AREA)
    rows = _area_weights(h, IMAGE_SIZE) @ grey  # (256, W)
    return (_area_weights(w, IMAGE_SIZE) @ np.ascontiguousarray(rows.T)).T


@functools.lru_cache(maxsize=8)
def _area_weights(src: int, dst: int):
    """(dst, src) sparse float32: output i averages the source interval [i s, (i + 1) s), s = src / dst.

    Source pixels count by their overlap with the interval, as in OpenCV's INTER_AREA.
    """
    import scipy.sparse

    scale = src / dst
    rows, cols, vals = [], [], []
    for i in range(dst):
        lo, hi = i * scale, (i + 1) * scale
        for j in range(int(lo), min(src, math.ceil(hi))):
            overlap = min(hi, j + 1) - max(lo, j)
            if overlap > 1e-9:
                rows.append(i)
                cols.append(j)
                vals.append(overlap / scale)
    return scipy.sparse.csr_matrix((np.array(vals, np.float32), (rows, cols)), shape=(dst, src))


def _prefilter(batch: np.ndarray) -> np.ndarray:
    """Whitening and local contrast normalisation of (B, 256, 256) images, float32.

    The low-passes as band-limited matmuls (:func:`_lowpass`): within 5e-6 of a float64
    FFT evaluation on values up to about 10 (the float32 FFTs this replaces: 2.3e-6).
    """
    w = 5
    img = np.log1p(batch.astype(np.float32))
    img = np.pad(img, ((0, 0), (w, w), (w, w)), mode="symmetric")  # 266 x 266
    with one_thread():  # small products: BLAS's threads would cost more than they give
        out = img - _lowpass(img)
        local = _lowpass(out**2)
    out = out / (0.2 + np.sqrt(np.abs(local)))
    return out[:, w:-w, w:-w]


@functools.lru_cache(maxsize=4)
def _pruned_bank(n: int):
    """Per filter: the band of frequency rows (or columns) where it is non-negligible.

    A filter below 1e-7 of its peak changes the float32 result by less than its rounding.
    The band is a circular range ``start, start + 1, ...`` of rows; taking those rows in
    that order shifts the spectrum by ``start`` rows, which multiplies the response by a
    phase ``exp(2 pi i start y / n)`` and leaves its magnitude unchanged. So the first
    pass of the inverse 2-D FFT runs over the band's rows only, the second pass over the
    columns kept after cropping, zero-padded to ``n`` by the FFT itself. Same magnitudes
    as ``abs(ifft2(spectrum * filter))``, about half the work.
    """
    bank = _cached_bank(n)
    plan = []
    for f in range(bank.shape[0]):
        mask = bank[f] > 1e-7 * bank[f].max()
        best = None
        for axis, occupied in ((0, mask.any(axis=1)), (1, mask.any(axis=0))):
            rows = _circular_band(occupied)
            if best is None or len(rows) < len(best[1]):
                best = (axis, rows)
        axis, rows = best
        values = bank[f][rows, :] if axis == 0 else bank[f][:, rows].T
        plan.append((axis, rows, np.ascontiguousarray(values)))
    return plan


def _circular_band(occupied: np.ndarray) -> np.ndarray:
    """Indices of the shortest circular range covering every True entry, in circular order."""
    n = len(occupied)
    idx = np.flatnonzero(occupied)
    if len(idx) == 0:
        return np.arange(1)
    # The largest circular gap between occupied entries is left out.
    gaps = np.diff(np.concatenate([idx, [idx[0] + n]]))
    g = int(np.argmax(gaps))
    start = idx[(g + 1) % len(idx)]
    length = n - (gaps[g] - 1)
    return (start + np.arange(length)) % n


def _gist_of_prefiltered(pre: np.ndarray) -> np.ndarray:
    """The exact Gabor stage: every response at full resolution (the reference)."""
    batch = pre.shape[0]
    padded = np.pad(pre, ((0, 0), (BOUNDARY, BOUNDARY), (BOUNDARY, BOUNDARY)), mode="symmetric")
    n = padded.shape[1]
    spectrum = scipy.fft.fft2(padded.astype(np.float32), workers=-1)  # (B, n, n) complex64
    spectrum_t = np.ascontiguousarray(spectrum.transpose(0, 2, 1))
    keep = slice(BOUNDARY, BOUNDARY + IMAGE_SIZE)
    cells = IMAGE_SIZE // N_BLOCKS
    plan = _pruned_bank(n)
    out = np.empty((batch, len(plan), N_BLOCKS, N_BLOCKS), dtype=np.float32)
    for f, (axis, rows, values) in enumerate(plan):
        # axis 0: the filter lives on frequency rows `rows`; 1: on columns (work transposed).
        source = spectrum if axis == 0 else spectrum_t
        part = source[:, rows, :]
        part *= values
        part = scipy.fft.ifft(part, axis=2, workers=-1, overwrite_x=True)[:, :, keep]
        # Second pass along contiguous memory: transposed into a zero-padded buffer.
        full = np.zeros((batch, IMAGE_SIZE, n), dtype=np.complex64)
        full[:, :, : len(rows)] = part.transpose(0, 2, 1)
        mag = np.abs(scipy.fft.ifft(full, axis=2, workers=-1, overwrite_x=True)[:, :, keep])
        sums = mag.reshape(batch, N_BLOCKS, cells, IMAGE_SIZE).sum(axis=2)
        sums = sums.reshape(batch, N_BLOCKS, N_BLOCKS, cells).sum(axis=3) / (cells * cells)
        # axis 0 ends as (x, y), axis 1 as (y, x); cells are indexed (row = y, col = x).
        out[:, f] = sums.transpose(0, 2, 1) if axis == 0 else sums
    return out.reshape(batch, DESCRIPTOR_SIZE)


# Sampling step of the fast Gabor stage, per scale (finest first): the response of scale s
# is evaluated on every DECIMATION[s]-th pixel in each direction (see _decimated_bank).
DECIMATION = (2, 4, 4, 8)

# Filter values below this fraction of their peak are left out of the fold: 24% fewer
# products than at 1e-7 (float32 rounding), for descriptors within 5e-6 (norm) of it on
# the Gardens Point and RTAB-Map frames.
FOLD_CUTOFF = 1e-5


@functools.lru_cache(maxsize=4)
def _decimated_bank(n: int, steps: tuple):
    """Sparse map from an (n*n,) spectrum to the folded spectra of the 32 filters.

    Filter ``f`` of scale ``s`` with step ``d = steps[s]`` and ``m = n // d``: the
    response at the pixels ``(d*i + c, d*j + c)``, ``c = (d - 1) / 2`` (the centres of
    d x d pixel groups; fractional positions are the trigonometric interpolation the DFT
    defines), is ``ifft2`` at size ``m x m`` of the filtered spectrum shifted by ``c``
    (a phase) and folded modulo ``m`` along both axes, divided by ``d**2``. That is
    exact (decimation in time), whatever the filter's band. Rows ``offset_f + m*a + b``
    of the matrix hold folded bin ``(a, b)``, also divided by ``m**2`` (the ``1 / m**2`` of
    ``ifft2``, so that the unscaled inverse DFT gives the response); only filter values
    above ``FOLD_CUTOFF`` of their peak are kept.
    """
    import scipy.sparse

    bank = _cached_bank(n)
    freq = np.fft.fftfreq(n, 1.0 / n)
    rows, cols, vals, layout = [], [], [], []
    offset = 0
    for f in range(bank.shape[0]):
        d = steps[f // N_ORIENTATIONS]
        if n % d or BOUNDARY % d or (IMAGE_SIZE // N_BLOCKS) % d:
            raise ValueError(f"decimation step {d} must divide {n}, {BOUNDARY} and {IMAGE_SIZE // N_BLOCKS}")
        m = n // d
        c = (d - 1) / 2
        g = bank[f].astype(np.float64)
        ky, kx = np.nonzero(g > FOLD_CUTOFF * g.max())
        rows.append(offset + (ky % m) * m + (kx % m))
        cols.append(ky * n + kx)
        vals.append(g[ky, kx] * np.exp(2j * np.pi * c * (freq[ky] + freq[kx]) / n) / (d * m) ** 2)
        layout.append((offset, d, m))
        offset += m * m
    # Column-major: each spectrum bin is read once and added to its few folded bins; 8-15%
    # faster than row-major, whose rows are short (1-2 nonzeros on the finest scale).
    matrix = scipy.sparse.csc_matrix(
        (np.concatenate(vals).astype(np.complex64), (np.concatenate(rows), np.concatenate(cols))),
        shape=(offset, n * n))
    matrix.sum_duplicates()
    return matrix, tuple(layout)


def _gist_of_prefiltered_decimated(pre: np.ndarray, steps: tuple = DECIMATION) -> np.ndarray:
    """The fast Gabor stage: each response sampled at the centres of d x d pixel groups.

    The block mean of ``|response|`` over a 64 x 64 cell becomes the mean over
    ``(64 / d)**2`` exact samples (the midpoint rule); the responses themselves are exact.
    One image at a time: its spectrum and folded spectra (2.5 MB) stay in cache, and
    OpenCV's 2-D DFTs of one image are 2-3x faster than scipy's batched ones.
    """
    matrix, layout = _decimated_bank(pre.shape[1] + 2 * BOUNDARY, tuple(steps))
    out = np.empty((len(pre), DESCRIPTOR_SIZE), dtype=np.float32)
    # Image i + 1's fold (a few long calls that release the GIL) runs on a second thread
    # while this one takes image i's inverse DFTs: half of the work on the other core.
    with ThreadPoolExecutor(max_workers=1) as pool:
        pending = pool.submit(_folded_spectra, pre[0], matrix)
        for i in range(len(pre)):
            folded = pending.result()
            if i + 1 < len(pre):
                pending = pool.submit(_folded_spectra, pre[i + 1], matrix)
            out[i] = _gist_of_folded(folded, layout)
    return out


def _folded_spectra(image: np.ndarray, matrix) -> np.ndarray:
    """:func:`_decimated_bank`'s map applied to the spectrum of one (256, 256) float32 image, padded."""
    # Symmetric padding (numpy's "symmetric" is OpenCV's BORDER_REFLECT), 2.7x faster
    # one image at a time than np.pad over the batch.
    padded = cv2.copyMakeBorder(image, *(BOUNDARY,) * 4, cv2.BORDER_REFLECT)
    spectrum = cv2.dft(padded, flags=cv2.DFT_COMPLEX_OUTPUT)  # (n, n, 2): complex64 in memory
    return matrix @ spectrum.view(np.complex64).ravel()


def _gist_of_folded(folded: np.ndarray, layout) -> np.ndarray:
    """The 512 values of one image from its folded spectra (overwritten by the responses)."""
    out = np.empty((N_SCALES, N_ORIENTATIONS, N_BLOCKS, N_BLOCKS), dtype=np.float32)
    for s in range(N_SCALES):
        offset, d, m = layout[s * N_ORIENTATIONS]
        block = folded[offset: offset + N_ORIENTATIONS * m * m].reshape(N_ORIENTATIONS, m, m)
        planes = block.view(np.float32).reshape(N_ORIENTATIONS, m, m, 2)
        for f in range(N_ORIENTATIONS):
            cv2.dft(planes[f], planes[f], flags=cv2.DFT_INVERSE)  # in place; 1 / m**2 is in the fold
        a, c = BOUNDARY // d, IMAGE_SIZE // N_BLOCKS // d
        mag = np.abs(block[:, a: a + N_BLOCKS * c, a: a + N_BLOCKS * c])  # (8, y, x)
        # Cell sums one axis at a time (rows, then columns): 2-3x faster than sum(axis=(2, 4)).
        sums = mag.reshape(N_ORIENTATIONS * N_BLOCKS, c, N_BLOCKS * c).sum(axis=1)
        out[s] = sums.reshape(N_ORIENTATIONS, N_BLOCKS, N_BLOCKS, c).sum(axis=3) / (c * c)
    return out.ravel()


def gist_descriptors(images, batch_size: int = 16, exact: bool = False) -> np.ndarray:
    """GIST of several images.

    Parameters
    ----------
    images : sequence of ndarray
        Each of shape (H, W) or (H, W, 3|4), any size and numeric dtype.
    batch_size : int
        Images transformed together (memory grows with it: about 10 MB an image).
    exact : bool
        False (default): the Gabor responses are sampled on a grid 2, 4, 4 and 8 times
        coarser than the pixels for scales 0-3 (:func:`_gist_of_prefiltered_decimated`;
        the samples are exact, the cell means become midpoint sums), about 4x faster.
        On the Gardens Point and RTAB-Map frames that moves a descriptor by at most 1.2%
        of its norm (the median value by 0.2%, a few small values by up to 17%). True:
        every response at full resolution, the reference ``LMgist`` computation.

    Returns
    -------
    descriptors : ndarray of shape (len(images), 512), float32
        Rows in the order documented in this module.
    """
    images = list(images)
    gabor = _gist_of_prefiltered if exact else _gist_of_prefiltered_decimated
    result = np.empty((len(images), DESCRIPTOR_SIZE), dtype=np.float32)
    for start in range(0, len(images), batch_size):
        chunk = np.stack([_to_grey(im) for im in images[start:start + batch_size]])
        result[start:start + len(chunk)] = gabor(_prefilter(chunk))
    return result


def gist_descriptor(image: np.ndarray, exact: bool = False) -> np.ndarray:
    """GIST of one image.

    Parameters
    ----------
    image : ndarray of shape (H, W) or (H, W, 3|4)
        Grey or colour (a colour image counts as the mean of its channels).
    exact : bool
        As in :func:`gist_descriptors`.

    Returns
    -------
    descriptor : ndarray of shape (512,), float32
        ``descriptor.reshape(4, 8, 4, 4)[scale, orientation, row, col]``.
    """
    return gist_descriptors([image], exact=exact)[0]
